// Off-plane segmentation outside the usual head poses (black-box testing, session 4): a level
// camera, and obstacles cut by the image border.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "stairs/stair_scene_support.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/obstacles/off_plane_segmentation.hpp"

namespace sg = stereoguide;

namespace {

sg::sim::Box solid_box(double x, double y, Eigen::Vector3d size_m) {
  sg::sim::Box b;
  b.T_world_box = Eigen::Isometry3d(Eigen::Translation3d(x, y, size_m.z() / 2));
  b.size_m = size_m;
  b.material.albedo_rgb = {0.3, 0.3, 0.8};
  b.material.texture = sg::sim::Texture::solid;
  return b;
}

}  // namespace

// Pitch 0: the floor point under the camera lies on its principal plane, where the floor
// homography normalised by h33 is undefined; the warp aborted on that precondition. A box 2 m
// ahead is found, its nearest footprint between its front face and 0.3 m beyond it.
TEST(OffPlaneEdgeCases, LevelCamera) {
  const auto head = sg::testing::default_head(0.5, 0.0);
  auto scene = sg::sim::default_stair_scene(2.0, 0.0, 3);
  scene.stairs.clear();
  scene.spheres.clear();
  scene.boxes.push_back(solid_box(2.2, 0.0, {0.4, 0.4, 0.4}));
  const auto img = sg::testing::render(scene, head, 1);
  const auto res = sg::obstacles::segment_off_plane(head.rig, img.left, img.right);
  bool at_box = false;
  for (const auto& r : res.regions)
    at_box = at_box || (r.nearest_distance_m > 1.95 && r.nearest_distance_m < 2.3);
  EXPECT_TRUE(at_box);
}

// A box whose foot is below the image: its lowest visible pixels are not where it stands, so its
// footprint is farther than it is (1.39 m for a front face at 1.2 m). The region says it is cut
// by the image border; a box wholly in view is not.
TEST(OffPlaneEdgeCases, RegionCutByTheImageBorderIsFlagged) {
  const auto head = sg::testing::default_head(1.6, 28.0);
  for (const bool cut : {true, false}) {
    auto scene = sg::sim::default_stair_scene(2.0, 0.0, 3);
    scene.stairs.clear();
    scene.spheres.clear();
    scene.boxes.push_back(cut ? solid_box(1.5, 0.0, {0.6, 0.6, 0.5})
                              : solid_box(2.2, 0.0, {0.4, 0.4, 0.3}));
    const auto img = sg::testing::render(scene, head, 2);
    sg::obstacles::OffPlaneOptions o;
    o.region = cv::Rect(0, 120, 640, 360);  // below the wall
    const auto res = sg::obstacles::segment_off_plane(head.rig, img.left, img.right, o);
    ASSERT_GE(res.regions.size(), 1u) << cut;
    for (const auto& r : res.regions) {
      const bool at_bottom = r.bbox_px.y + r.bbox_px.height >= 476;
      EXPECT_EQ(r.cut_by_image_border, at_bottom) << cut << " " << r.bbox_px;
      if (cut) {
        EXPECT_TRUE(r.cut_by_image_border) << r.bbox_px;
      }
    }
  }
  // Review finding: a box running out past the left edge stops at the band the right camera
  // does not see (here x = 12), not at the image border, and was not flagged.
  auto scene = sg::sim::default_stair_scene(2.0, 0.0, 3);
  scene.stairs.clear();
  scene.spheres.clear();
  scene.boxes.push_back(solid_box(1.9, 0.95, {0.6, 0.6, 0.5}));
  const auto img = sg::testing::render(scene, head, 2);
  sg::obstacles::OffPlaneOptions o;
  o.region = cv::Rect(0, 120, 640, 360);
  const auto res = sg::obstacles::segment_off_plane(head.rig, img.left, img.right, o);
  bool any_left = false;
  for (const auto& r : res.regions) {
    if (r.bbox_px.x > 30) continue;  // the old rule flagged only x ≤ 4
    any_left = true;
    EXPECT_TRUE(r.cut_by_image_border) << r.bbox_px;
  }
  std::ostringstream listed;
  for (const auto& r : res.regions)
    listed << r.bbox_px << " area " << r.area_px << " cut " << r.cut_by_image_border << "; ";
  EXPECT_TRUE(any_left) << "no region at the left border: " << listed.str();
}

// Input from outside (the Python binding) is checked, not asserted: each bad argument is an Error
// naming it; the good input passes.
TEST(OffPlaneEdgeCases, CheckInputNamesTheBadArgument) {
  const auto head = sg::testing::default_head(1.2, 20.0);
  const cv::Mat good(head.rig.image_size(), CV_8UC3, cv::Scalar::all(0));
  const cv::Mat small(head.rig.image_size() / 2, CV_8UC3), grey(head.rig.image_size(), CV_8UC1);
  auto where = [&](const sg::StereoRig& rig, const cv::Mat& l, const cv::Mat& r,
                   const sg::obstacles::OffPlaneOptions& o) -> std::string {
    try {
      sg::obstacles::check_off_plane_input(rig, l, r, o, "obstacles");
    } catch (const sg::Error& e) {
      return e.where();
    }
    return "passed";
  };
  ASSERT_TRUE(head.rig.ground.has_value());
  EXPECT_EQ(where(head.rig, good, good, {}), "passed");
  EXPECT_EQ(where(head.rig, small, good, {}), "obstacles:left");
  EXPECT_EQ(where(head.rig, good, grey, {}), "obstacles:right");
  sg::obstacles::OffPlaneOptions o;
  o.min_area_px = 0;
  EXPECT_EQ(where(head.rig, good, good, o), "obstacles:min_area_px");
  o = {};
  o.threshold_factor = std::nan("");
  EXPECT_EQ(where(head.rig, good, good, o), "obstacles:threshold_factor");
  sg::StereoRig no_floor = head.rig;
  no_floor.ground.reset();
  EXPECT_EQ(where(no_floor, good, good, {}), "obstacles:rig");
}
