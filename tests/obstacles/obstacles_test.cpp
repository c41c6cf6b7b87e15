// Floor warp, off-plane segmentation and the stereo floor-plane fit against simulator truth.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "stairs/stair_scene_support.hpp"
#include "stereoguide/geometry/plane_homography.hpp"
#include "stereoguide/obstacles/floor_plane_fit.hpp"
#include "stereoguide/obstacles/floor_warp.hpp"
#include "stereoguide/obstacles/off_plane_segmentation.hpp"

namespace sg = stereoguide;

TEST(FloorWarp, MapsFloorPointsToTheirRightPixels) {
  const auto head = sg::testing::random_head(21);
  const auto maps = sg::obstacles::floor_warp_maps(head.rig, cv::Rect(0, 200, 640, 280));
  std::mt19937 rng(3);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const int u = std::uniform_int_distribution<int>(0, 639)(rng),
              v = std::uniform_int_distribution<int>(200, 479)(rng);
    const auto p = sg::floor_point_from_left_pixel(head.rig, Eigen::Vector2d(u, v));
    ASSERT_TRUE(p);
    const auto q = head.rig.right.project_if_in_front(head.rig.T_right_left * *p);
    ASSERT_TRUE(q);
    EXPECT_NEAR(maps.map_u.at<float>(v, u), q->x(), 2e-3);
    EXPECT_NEAR(maps.map_v.at<float>(v, u), q->y(), 2e-3);
    ++checked;
  }
  EXPECT_EQ(checked, 200);
  EXPECT_EQ(maps.map_u.at<float>(10, 10), -1.0f);  // outside the region
}

TEST(OffPlane, FindsStairAndBallNotTheEmptyFloor) {
  const auto head = sg::testing::random_head(22);
  auto scene = sg::sim::default_stair_scene(2.0, 10.0, 3);
  const auto img = sg::testing::render(scene, head, 1);
  const auto res = sg::obstacles::segment_off_plane(head.rig, img.left, img.right);
  ASSERT_GE(res.regions.size(), 1u);
  // Every region's nearest footprint lies between the camera and the wall, and one is at the stair.
  const auto truth =
      sg::sim::stair_measurement_truth(scene.stairs[0], head.rig.left, head.T_world_left);
  bool at_stair = false;
  for (const auto& r : res.regions) {
    EXPECT_GT(r.nearest_distance_m, 0.5);
    EXPECT_LT(r.nearest_distance_m, 9.0);
    at_stair = at_stair || std::abs(r.nearest_distance_m - truth.distance_m) < 0.3;
  }
  EXPECT_TRUE(at_stair);

  // The same head over an empty floor: no off-plane region (wall far away excluded by the region).
  scene.stairs.clear();
  scene.spheres.clear();
  const auto empty = sg::testing::render(scene, head, 2);
  sg::obstacles::OffPlaneOptions o;
  o.region = cv::Rect(0, 240, 640, 240);
  const auto res2 = sg::obstacles::segment_off_plane(head.rig, empty.left, empty.right, o);
  EXPECT_EQ(res2.regions.size(), 0u);
}

TEST(FloorPlaneFit, AgreesWithTheTruePlane) {
  const auto head = sg::testing::random_head(23);
  auto scene = sg::sim::default_stair_scene(3.0, 0.0, 3);
  const auto img = sg::testing::render(scene, head, 3);
  const auto fit = sg::obstacles::estimate_floor_plane_from_stereo(head.rig, img.left, img.right);
  ASSERT_TRUE(fit) << fit.message();
  std::printf("floor fit: %d matched, %d inliers, rms %.4f m, angle %.3f deg, height diff %.4f m\n",
              fit->matched_points, fit->inliers, fit->rms_m, *fit->normal_angle_deg,
              *fit->height_difference_m);
  EXPECT_GT(fit->inliers, 30);
  EXPECT_LT(*fit->normal_angle_deg, 1.0);
  EXPECT_LT(std::abs(*fit->height_difference_m), 0.02);
}

TEST(FloorWarp, GridInterpolatedMapsMatchTheExactOnes) {
  // Random test heads (focal 500–750 px, k1 scaled 0.5–2×).
  for (std::uint64_t seed : {21u, 24u, 25u}) {
    const auto head = sg::testing::random_head(seed);
    const cv::Rect region(0, 150, 640, 330);
    const auto exact = sg::obstacles::floor_warp_maps_cropped(head.rig, region, 1);
    const auto grid = sg::obstacles::floor_warp_maps_cropped(head.rig, region, 16);
    ASSERT_EQ(exact.map_u.size(), region.size());
    double max_err = 0;
    for (int y = 0; y < region.height; ++y)
      for (int x = 0; x < region.width; ++x) {
        if (exact.map_u.at<float>(y, x) < 0) continue;
        max_err = std::max({max_err,
                            static_cast<double>(
                                std::abs(exact.map_u.at<float>(y, x) - grid.map_u.at<float>(y, x))),
                            static_cast<double>(std::abs(exact.map_v.at<float>(y, x) -
                                                         grid.map_v.at<float>(y, x)))});
      }
    EXPECT_LT(max_err, 0.05) << "seed " << seed;
    // The full-size map is the cropped one placed in the image.
    const auto full = sg::obstacles::floor_warp_maps(head.rig, region, 16);
    EXPECT_EQ(full.map_u.at<float>(region.y + 7, 33), grid.map_u.at<float>(7, 33));
    EXPECT_EQ(full.map_u.at<float>(10, 10), -1.0f);
  }
}

TEST(OffPlane, RegionSizedResultEqualsTheFullSizeOne) {
  const auto head = sg::testing::random_head(22);
  const auto img = sg::testing::render(sg::sim::default_stair_scene(2.0, 10.0, 3), head, 1);
  sg::obstacles::OffPlaneOptions o;
  o.region = cv::Rect(150, 150, 300, 250);
  const auto full = sg::obstacles::segment_off_plane(head.rig, img.left, img.right, o);
  o.full_size_outputs = false;
  o.find_regions = false;
  const auto crop = sg::obstacles::segment_off_plane(head.rig, img.left, img.right, o);
  ASSERT_EQ(crop.mask.size(), o.region.size());
  EXPECT_EQ(crop.region, o.region);
  EXPECT_EQ(cv::countNonZero(crop.mask != full.mask(o.region)), 0);
  EXPECT_GT(cv::countNonZero(crop.mask), 100);
  EXPECT_TRUE(crop.regions.empty());
  EXPECT_FALSE(full.regions.empty());
}

// The photometric normalisation on a region mostly of one flat colour (a mat on the floor filling
// it), with the right camera 15 % brighter: the gain comes from the textured pixels, so neither
// mat nor floor looks off the plane. (A ratio of MADs took the gain from the mat's noise and made
// the floor texture around it look off-plane.)
TEST(OffPlane, FlatMatFillingTheRegionWithUnequalExposures) {
  auto scene = sg::sim::default_stair_scene(2.0, 0.0, 3);
  scene.stairs.clear();
  scene.spheres.clear();
  sg::sim::Box mat;
  mat.T_world_box =
      Eigen::Translation3d(2.2, 0.0, 0.001) * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ());
  mat.size_m = {0.6, 0.8, 0.002};
  mat.material.albedo_rgb = {0.15, 0.65, 0.2};
  mat.material.texture = sg::sim::Texture::solid;
  scene.boxes.push_back(mat);
  for (int i : {2, 3}) {  // the two long lenses: the mat fills most of the region
    const auto head = sg::testing::random_head_for_lens(600 + i, i);
    const auto img = sg::testing::render(scene, head, 700 + i);
    cv::Mat brighter;
    img.right.convertTo(brighter, -1, 1.15, -6.0);
    // The region: the mat's image plus a 10 px margin.
    std::vector<cv::Point2f> corners;
    for (double x : {-0.3, 0.3})
      for (double y : {-0.4, 0.4}) {
        const Eigen::Vector3d p_world = mat.T_world_box * Eigen::Vector3d(x, y, 0.001);
        const auto q = head.rig.left.project_if_in_front(head.T_world_left.inverse() * p_world);
        ASSERT_TRUE(q);
        corners.emplace_back(static_cast<float>(q->x()), static_cast<float>(q->y()));
      }
    const cv::Rect box = cv::boundingRect(corners);
    sg::obstacles::OffPlaneOptions o;
    o.region = cv::Rect(box.x - 10, box.y - 10, box.width + 20, box.height + 20) &
               cv::Rect(0, 0, 640, 480);
    o.find_regions = false;
    o.full_size_outputs = false;
    const auto res = sg::obstacles::segment_off_plane(head.rig, img.left, brighter, o);
    const double frac =
        static_cast<double>(cv::countNonZero(res.mask)) / static_cast<double>(res.mask.total());
    EXPECT_LT(frac, 0.005) << "head " << i;
  }
}
