// Geometry of the stair stages (stairs/stair_geometry.hpp) against the simulator's exact scene:
// round trips of the pixel maps, heights on the riser plane and the riser-top coverage.
#include "stereoguide/stairs/stair_geometry.hpp"

#include <gtest/gtest.h>

#include "stairs/stair_scene_support.hpp"

namespace sg = stereoguide;

TEST(StairGeometry, IdealAndDistortedPixelsRoundTrip) {
  const auto h = sg::testing::random_head(11);
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(3, 4), Eigen::Vector2d(320, 240),
                                   Eigen::Vector2d(600, 450), Eigen::Vector2d(10, 470)}) {
    const auto qi = sg::stairs::to_ideal_px(h.rig.left, q);
    ASSERT_TRUE(qi);
    EXPECT_LT((sg::stairs::to_distorted_px(h.rig.left, *qi) - q).norm(), 1e-9);
  }
}

TEST(StairGeometry, FloorPointAndRiserHeightOfTheTrueEdges) {
  const auto h = sg::testing::default_head();
  const auto scene = sg::sim::default_stair_scene(2.3, 12.0, 3);
  const auto kp = sg::sim::stair_key_points(scene.stairs[0]);
  const auto base =
      sg::testing::true_line_ideal(h, kp.baseline_left_world, kp.baseline_right_world);
  const auto top = sg::testing::true_line_ideal(h, kp.riser_top_edges_world[0].first,
                                                kp.riser_top_edges_world[0].second);
  const Eigen::Isometry3d T_left_world = h.T_world_left.inverse();
  const auto a = sg::stairs::floor_point_of_ideal_px(h.rig, base.start());
  const auto b = sg::stairs::floor_point_of_ideal_px(h.rig, base.end());
  ASSERT_TRUE(a && b);
  // The baseline's ends lie on the floor where the true corners are (in some order).
  const Eigen::Vector3d ta = T_left_world * kp.baseline_left_world,
                        tb = T_left_world * kp.baseline_right_world;
  EXPECT_LT(std::min((*a - ta).norm(), (*a - tb).norm()), 1e-9);
  EXPECT_LT(std::min((*b - ta).norm(), (*b - tb).norm()), 1e-9);
  const auto height = sg::stairs::height_on_riser(h.rig, *a, *b, top);
  ASSERT_TRUE(height);
  EXPECT_NEAR(*height, scene.stairs[0].rise_m, 1e-9);
  // The whole riser top covers the baseline; its left half covers half of it.
  const auto full = sg::stairs::riser_top_coverage(h.rig, base, top);
  ASSERT_TRUE(full);
  EXPECT_NEAR(*full, 1.0, 1e-6);
  auto half = top;
  half.t_max = 0.5 * (top.t_min + top.t_max);
  const auto part = sg::stairs::riser_top_coverage(h.rig, base, half);
  ASSERT_TRUE(part);
  EXPECT_NEAR(*part, 0.5, 0.02);  // perspective: equal image lengths are not equal widths
  // A point of the sky has no floor point.
  EXPECT_FALSE(sg::stairs::floor_point_of_ideal_px(h.rig, {320, -2000}));
}

TEST(StairGeometry, ReversedLineIsTheSameLineTurnedAround) {
  const auto h = sg::testing::default_head();
  const auto scene = sg::sim::default_stair_scene(2.0, -20.0, 2);
  const auto k = sg::sim::stair_key_points(scene.stairs[0]);
  const auto L = sg::testing::true_line_ideal(h, k.baseline_left_world, k.baseline_right_world);
  const auto R = sg::stairs::reversed(L);
  EXPECT_LT((R.start() - L.end()).norm(), 1e-9);
  EXPECT_LT((R.end() - L.start()).norm(), 1e-9);
  const Eigen::Vector2d q(100, 200);
  EXPECT_NEAR(R.distance_px(q), -L.distance_px(q), 1e-9);
  const auto RR = sg::stairs::reversed(R);
  EXPECT_LT((RR.start() - L.start()).norm(), 1e-9);
  EXPECT_NEAR(RR.offset_px, L.offset_px, 1e-12);
}
