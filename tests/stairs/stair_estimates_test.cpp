// The estimate stages (stairs/floor_constraint_estimate.hpp, triangulated_estimate.hpp,
// combined_estimate.hpp) from the true edges of a simulated stair, against its truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stairs/stair_scene_support.hpp"
#include "stereoguide/stairs/combined_estimate.hpp"
#include "stereoguide/stairs/floor_constraint_estimate.hpp"
#include "stereoguide/stairs/stair_geometry.hpp"
#include "stereoguide/stairs/triangulated_estimate.hpp"

namespace sg = stereoguide;

namespace {

struct TrueEdges {
  sg::testing::HeadSample head;
  sg::sim::Scene scene;
  sg::sim::StairMeasurementTruth truth;
  sg::features::RefinedLine base, top;
};

TrueEdges true_edges(double distance_m, double yaw_deg, double sigma_px) {
  TrueEdges t;
  t.head = sg::testing::default_head();
  t.scene = sg::sim::default_stair_scene(distance_m, yaw_deg, 3);
  t.scene.spheres.clear();
  const auto kp = sg::sim::stair_key_points(t.scene.stairs[0]);
  // The angle's σ in proportion, as a line fit's (rms/√Σt² against rms/√N).
  t.base = sg::testing::true_line_ideal(t.head, kp.baseline_left_world, kp.baseline_right_world,
                                        sigma_px, 2e-3 * sigma_px);
  t.top =
      sg::testing::true_line_ideal(t.head, kp.riser_top_edges_world[0].first,
                                   kp.riser_top_edges_world[0].second, sigma_px, 2e-3 * sigma_px);
  if (t.base.direction.x() < 0) t.base = sg::stairs::reversed(t.base);
  t.truth =
      sg::sim::stair_measurement_truth(t.scene.stairs[0], t.head.rig.left, t.head.T_world_left);
  return t;
}

}  // namespace

TEST(FloorConstraintEstimate, ExactLinesGiveTheTruth) {
  const auto t = true_edges(2.6, -18.0, 0.05);
  const auto fc = sg::stairs::estimate_floor_constraint(t.head.rig, t.base, t.top, {});
  ASSERT_TRUE(fc) << fc.message();
  EXPECT_NEAR(fc->estimate.distance_m, t.truth.distance_m, 1e-9);
  EXPECT_NEAR(fc->estimate.yaw_deg, t.truth.yaw_deg, 1e-7);
  ASSERT_TRUE(fc->estimate.step_height_m);
  EXPECT_NEAR(*fc->estimate.step_height_m, t.truth.step_height_m, 1e-9);
  EXPECT_LT((fc->estimate.endpoints_left_m[0] - t.truth.endpoint_a_left).norm(), 1e-9);
  EXPECT_LT((fc->estimate.endpoints_left_m[1] - t.truth.endpoint_b_left).norm(), 1e-9);
  // 1σ: positive, and twice the line σ gives twice the distance σ (first order).
  EXPECT_GT(fc->sigma.distance_m, 0);
  EXPECT_GT(fc->sigma.yaw_deg, 0);
  ASSERT_TRUE(fc->sigma.step_height_m);
  const auto t2 = true_edges(2.6, -18.0, 0.10);
  const auto fc2 = sg::stairs::estimate_floor_constraint(t2.head.rig, t2.base, t2.top, {});
  ASSERT_TRUE(fc2);
  EXPECT_NEAR(fc2->sigma.distance_m / fc->sigma.distance_m, 2.0, 0.02);
  // Without a riser top: no step height, and no σ for it.
  const auto no_top = sg::stairs::estimate_floor_constraint(t.head.rig, t.base, std::nullopt, {});
  ASSERT_TRUE(no_top);
  EXPECT_FALSE(no_top->estimate.step_height_m);
  EXPECT_FALSE(no_top->sigma.step_height_m);
}

TEST(FloorConstraintEstimate, ABaselineAboveTheHorizonIsOutOfView) {
  auto t = true_edges(2.0, 0.0, 0.05);
  t.base.centroid.y() -= 2000;  // far above the horizon
  t.base.offset_px = t.base.normal.dot(t.base.centroid);
  const auto fc = sg::stairs::estimate_floor_constraint(t.head.rig, t.base, t.top, {});
  ASSERT_FALSE(fc);
  EXPECT_EQ(fc.reason(), sg::FailureKind::out_of_view);
}

TEST(TriangulatedEstimate, RenderedBaselineEndsTriangulateOnTheFloor) {
  const auto t = true_edges(2.0, 10.0, 0.05);
  const auto img = sg::testing::render(t.scene, t.head, 21);
  const std::array<Eigen::Vector2d, 2> ends_px{
      sg::stairs::to_distorted_px(t.head.rig.left, t.base.start()),
      sg::stairs::to_distorted_px(t.head.rig.left, t.base.end())};
  const auto m = sg::stairs::match_baseline_ends(
      t.head.rig, img.left, img.right, ends_px,
      {t.truth.endpoint_a_left.z(), t.truth.endpoint_b_left.z()}, {});
  ASSERT_TRUE(m[0] && m[1]);
  EXPECT_LT((m[0]->point.p_left - t.truth.endpoint_a_left).norm(), 0.03);
  EXPECT_LT((m[1]->point.p_left - t.truth.endpoint_b_left).norm(), 0.03);
  EXPECT_FALSE(sg::stairs::baseline_off_floor(t.head.rig, m, ends_px, {}));
  const auto te = sg::stairs::estimate_triangulated(t.head.rig, m, ends_px, t.top, {});
  ASSERT_TRUE(te);
  EXPECT_NEAR(te->estimate.distance_m, t.truth.distance_m, 0.02);
  EXPECT_NEAR(te->estimate.yaw_deg, t.truth.yaw_deg, 1.5);
  EXPECT_GT(te->sigma.distance_m, 0);
  // The same ends moved 20 cm up, seen exactly by both cameras: off the floor, refused.
  sg::stairs::EndpointMatches up = m;
  for (int e = 0; e < 2; ++e) {
    // The floor normal points from the floor toward the camera: up.
    const Eigen::Vector3d p = up[e]->point.p_left + 0.2 * t.head.rig.ground->normal_left;
    up[e]->point.p_left = p;
    up[e]->q_right_px = t.head.rig.right.project(t.head.rig.T_right_left * p);
  }
  const std::array<Eigen::Vector2d, 2> up_px{t.head.rig.left.project(up[0]->point.p_left),
                                             t.head.rig.left.project(up[1]->point.p_left)};
  const auto off = sg::stairs::baseline_off_floor(t.head.rig, up, up_px, {});
  ASSERT_TRUE(off);
  EXPECT_EQ(off->reason, sg::FailureKind::rejected);
  // "… triangulate A mm and B mm from the floor plane …": both about 200 mm.
  int a_mm = 0, b_mm = 0;
  ASSERT_EQ(std::sscanf(off->message.c_str(),
                        "the baseline's end points triangulate %d mm and %d mm", &a_mm, &b_mm),
            2)
      << off->message;
  EXPECT_NEAR(a_mm, 200, 30);
  EXPECT_NEAR(b_mm, 200, 30);
  EXPECT_FALSE(sg::stairs::estimate_triangulated(t.head.rig, up, up_px, t.top, {}));
}

TEST(CombinedEstimate, InverseVarianceMeanOfTheTwoMethods) {
  sg::stairs::MethodEstimate fc, te;
  fc.estimate.distance_m = 2.0;
  fc.sigma.distance_m = 0.01;
  te.estimate.distance_m = 2.03;
  te.sigma.distance_m = 0.01;
  fc.estimate.yaw_deg = 10;
  fc.sigma.yaw_deg = 0.1;
  te.estimate.yaw_deg = 13;
  te.sigma.yaw_deg = 0.3;
  fc.estimate.step_height_m = 0.10;
  fc.sigma.step_height_m = 0.001;
  te.estimate.step_height_m = 0.11;
  te.sigma.step_height_m = 0.002;
  const auto c = sg::stairs::combine_estimates(fc, te);
  EXPECT_NEAR(c.estimate.distance_m, 2.015, 1e-12);
  EXPECT_NEAR(c.sigma.distance_m, 0.01 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(c.estimate.yaw_deg, (10 / 0.01 + 13 / 0.09) / (1 / 0.01 + 1 / 0.09), 1e-9);
  ASSERT_TRUE(c.estimate.step_height_m && c.sigma.step_height_m);
  EXPECT_NEAR(*c.estimate.step_height_m, 0.102, 1e-12);
  EXPECT_NEAR(*c.sigma.step_height_m, std::sqrt(1 / (1e6 + 2.5e5)), 1e-12);
  // Without the triangulation: the floor constraint, unchanged.
  const auto only = sg::stairs::combine_estimates(fc, std::nullopt);
  EXPECT_EQ(only.estimate.distance_m, 2.0);
  EXPECT_EQ(only.sigma.distance_m, 0.01);
}
