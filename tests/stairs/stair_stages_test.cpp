// The colour path's stages one by one (stairs/stair_detector.hpp) on one rendered stair, each
// against the simulator's truth: off-plane check, contrast edges, Hough, baseline choice.
#include <gtest/gtest.h>

#include "stairs/stair_scene_support.hpp"
#include "stereoguide/stairs/baseline_choice.hpp"
#include "stereoguide/stairs/colour_candidate.hpp"
#include "stereoguide/stairs/contrast_edges.hpp"
#include "stereoguide/stairs/off_plane_check.hpp"
#include "stereoguide/stairs/region_undistorter.hpp"
#include "stereoguide/stairs/stair_hough.hpp"

namespace sg = stereoguide;
using sg::testing::HeadSample;

namespace {

struct Rendered {
  HeadSample head;
  sg::sim::Scene scene;
  sg::sim::StereoImages img;
};

const Rendered& stair_at_2m() {
  static const Rendered r = [] {
    Rendered x;
    x.head = sg::testing::default_head();
    x.scene = sg::sim::default_stair_scene(2.2, 15.0, 3);
    x.scene.spheres.clear();
    x.img = sg::testing::render(x.scene, x.head, 3);
    return x;
  }();
  return r;
}

// Distance of a point from a line through two points (px).
double distance_to_line(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = (b - a).normalized();
  return std::abs(d.x() * (q - a).y() - d.y() * (q - a).x());
}

}  // namespace

TEST(OffPlaneCheck, AStairStandsOffTheFloorAndAMatDoesNot) {
  const auto& r = stair_at_2m();
  const auto c = sg::stairs::find_colour_candidate(r.img.left, {});
  ASSERT_TRUE(c);
  const auto off = sg::stairs::check_off_plane(r.head.rig, r.img.left, r.img.right, *c, {});
  ASSERT_TRUE(off) << off.message();
  EXPECT_GT(*off, 2 * sg::stairs::StairOptions{}.min_off_plane_fraction);
  // The same colour as a mat 2 mm thick.
  auto s = r.scene;
  s.stairs.clear();
  sg::sim::Box mat;
  mat.T_world_box = Eigen::Translation3d(2.2, 0, 0.001) * Eigen::Isometry3d::Identity();
  mat.size_m = {0.6, 0.8, 0.002};
  mat.material.albedo_rgb = {0.15, 0.65, 0.2};
  s.boxes.push_back(mat);
  const auto img = sg::testing::render(s, r.head, 4);
  const auto cm = sg::stairs::find_colour_candidate(img.left, {});
  ASSERT_TRUE(cm);
  const auto flat = sg::stairs::check_off_plane(r.head.rig, img.left, img.right, *cm, {});
  ASSERT_FALSE(flat);
  EXPECT_EQ(flat.reason(), sg::FailureKind::rejected);
  EXPECT_EQ(flat.message(), "the colour region lies on the floor plane");
}

TEST(ContrastEdges, TheStairAndItsSurroundingsAreFarApartOnTheContrastImage) {
  const auto& r = stair_at_2m();
  const auto c = sg::stairs::find_colour_candidate(r.img.left, {});
  ASSERT_TRUE(c);
  const auto colours = sg::stairs::blob_and_ring_colours(r.img.left, *c);
  EXPECT_GT(colours.inside[1], colours.inside[2] + 40);        // green inside
  EXPECT_LT(std::abs(colours.ring[1] - colours.ring[2]), 40);  // floor around it
  const auto proj = sg::stairs::colour_contrast_image(r.img.left, *c);
  ASSERT_TRUE(proj);
  ASSERT_EQ(proj->size(), c->region.size());
  // Mean of the blob's pixels and of the rest: ≈ 128 ± 75 (scaled to 150 grey levels apart).
  const double in = cv::mean(*proj, c->blob_mask)[0];
  const double out = cv::mean(*proj, c->blob_mask == 0)[0];
  EXPECT_GT(in - out, 100);
  // A blob with no chroma against its surroundings has no contrast direction.
  sg::stairs::ColourCandidate grey = *c;
  cv::Mat flat(r.img.left.size(), CV_8UC3, cv::Scalar(90, 90, 90));
  EXPECT_FALSE(sg::stairs::colour_contrast_image(flat, grey));
}

TEST(ContrastEdges, EdgePointsLieOnTheTrueBaseline) {
  const auto& r = stair_at_2m();
  const auto c = sg::stairs::find_colour_candidate(r.img.left, {});
  ASSERT_TRUE(c);
  const auto proj = sg::stairs::colour_contrast_image(r.img.left, *c);
  ASSERT_TRUE(proj);
  const auto edges = sg::stairs::region_edge_points(r.head.rig.left, *proj, c->region, {});
  ASSERT_EQ(edges.points_ideal_px.size(), edges.gradients.size());
  const auto kp = sg::sim::stair_key_points(r.scene.stairs[0]);
  const auto base =
      sg::testing::true_line_ideal(r.head, kp.baseline_left_world, kp.baseline_right_world);
  // The points within 1 px of the true baseline: many, and within 0.2 px on average.
  int n = 0;
  double sum = 0;
  for (const auto& q : edges.points_ideal_px) {
    const double d = distance_to_line(q, base.start(), base.end());
    const double t = base.direction.dot(q - base.centroid);
    if (d < 1.0 && t > base.t_min + 5 && t < base.t_max - 5) {
      ++n;
      sum += base.distance_px(q);
    }
  }
  EXPECT_GT(n, 0.8 * base.length_px());
  EXPECT_LT(std::abs(sum / std::max(n, 1)), 0.2);
}

TEST(RegionUndistorter, MatchesTheExactUndistortion) {
  const auto h = sg::testing::random_head(5);
  const cv::Rect region(100, 150, 300, 200);
  const sg::stairs::RegionUndistorter u(h.rig.left, region);
  double worst = 0;
  for (double y = 150; y < 350; y += 7.3)
    for (double x = 100; x < 400; x += 11.1) {
      const auto fast = u.ideal_px({x, y});
      const auto exact = sg::stairs::to_ideal_px(h.rig.left, {x, y});
      ASSERT_TRUE(fast && exact);
      worst = std::max(worst, (*fast - *exact).norm());
    }
  EXPECT_LT(worst, 1e-4);
}

TEST(StairHough, LinesOfTheRegionInImageCoordinates) {
  // Edge points of two horizontal lines far from the image origin, gradients along v.
  sg::stairs::EdgeSet e;
  for (int k = 0; k < 200; ++k) {
    e.points_ideal_px.emplace_back(300 + k, 350.0);
    e.gradients.emplace_back(0, 1);
    e.points_ideal_px.emplace_back(300 + k, 330.0);
    e.gradients.emplace_back(0, -1);
  }
  const auto lines = sg::stairs::hough_stair_lines(e, {});
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& l : lines) {
    EXPECT_NEAR(std::abs(std::sin(l.theta_rad)), 1.0, 1e-3);
    const double v = l.rho_px / std::sin(l.theta_rad);
    EXPECT_TRUE(std::abs(v - 350) < 1.0 || std::abs(v - 330) < 1.0) << v;
  }
}

TEST(BaselineChoice, MaskFractionAlongALine) {
  const auto h = sg::testing::default_head();
  sg::stairs::RegionMask m{cv::Mat::zeros(100, 200, CV_8U), cv::Rect(200, 200, 200, 100)};
  m.mask(cv::Rect(0, 0, 200, 50)).setTo(255);  // top half of the region
  // A line through the region's middle row, in ideal pixels of the distorted row 250.
  const auto a = sg::stairs::to_ideal_px(h.rig.left, {220, 250});
  const auto b = sg::stairs::to_ideal_px(h.rig.left, {380, 250});
  ASSERT_TRUE(a && b);
  sg::features::RefinedLine L;
  L.centroid = 0.5 * (*a + *b);
  L.direction = (*b - *a).normalized();
  L.normal = {L.direction.y(), -L.direction.x()};
  if (L.normal.y() < 0) L = sg::stairs::reversed(L);
  L.t_min = -0.5 * (*b - *a).norm();
  L.t_max = -L.t_min;
  EXPECT_NEAR(sg::stairs::mask_fraction_along(m, h.rig.left, L, -10), 1.0, 1e-12);  // above
  EXPECT_NEAR(sg::stairs::mask_fraction_along(m, h.rig.left, L, 10), 0.0, 1e-12);   // below
}

TEST(BaselineChoice, TheBaselineAndRiserTopAreTheTrueEdges) {
  const auto& r = stair_at_2m();
  const auto c = sg::stairs::find_colour_candidate(r.img.left, {});
  ASSERT_TRUE(c);
  const auto proj = sg::stairs::colour_contrast_image(r.img.left, *c);
  ASSERT_TRUE(proj);
  const auto edges = sg::stairs::region_edge_points(r.head.rig.left, *proj, c->region, {});
  const auto lines = sg::stairs::hough_stair_lines(edges, {});
  const auto choice = sg::stairs::choose_baseline(
      r.head.rig, edges, lines, sg::stairs::RegionMask{c->blob_mask, c->region}, {});
  ASSERT_TRUE(choice) << choice.message();
  const auto kp = sg::sim::stair_key_points(r.scene.stairs[0]);
  const auto base =
      sg::testing::true_line_ideal(r.head, kp.baseline_left_world, kp.baseline_right_world);
  const auto top = sg::testing::true_line_ideal(r.head, kp.riser_top_edges_world[0].first,
                                                kp.riser_top_edges_world[0].second);
  for (const auto& q : {choice->baseline.start(), choice->baseline.end()})
    EXPECT_LT(distance_to_line(q, base.start(), base.end()), 0.3);
  ASSERT_TRUE(choice->riser_top);
  for (const auto& q : {choice->riser_top->start(), choice->riser_top->end()})
    EXPECT_LT(distance_to_line(q, top.start(), top.end()), 0.3);
  EXPECT_GE(choice->riser_top_coverage, 0.9);
  EXPECT_GT(choice->baseline.direction.x(), 0);  // toward increasing u
  // Nothing of the stair: no candidate.
  const sg::stairs::RegionMask none{cv::Mat::zeros(c->region.size(), CV_8U), c->region};
  const auto no = sg::stairs::choose_baseline(r.head.rig, edges, lines, none, {});
  ASSERT_FALSE(no);
  EXPECT_EQ(no.reason(), sg::FailureKind::not_found);
}
