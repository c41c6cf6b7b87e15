// Stair scenes outside the accuracy test's envelope that once gave a wrong number, a misleading
// reason or no detection (black-box testing through the CLI, session 4): a stair turned beyond 45°,
// a red stair (hue range through 0), a stair wider than the view, a level camera.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "stairs/stair_scene_support.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/sim/scene_file.hpp"
#include "stereoguide/stairs/stair_detector.hpp"
#include "support/test_support.hpp"

namespace sg = stereoguide;

namespace {}  // namespace

// Beyond ~45° of yaw the stair's side face is seen more squarely than its front: its bottom edge
// is longer in the image and also has the colour above and the floor below, and the edge above it
// (the first tread's side) is 10 cm up. It was taken for the baseline: at 50° the stair was
// reported at 1.13 m and −40° (truth 1.29 m, 50°). The front's riser top spans its whole baseline,
// the side's only one tread of it.
TEST(StairDetectorEdgeCases, StairTurnedBeyond45DegreesIsMeasuredOnItsFront) {
  const auto head = sg::testing::default_head();
  for (const double yaw : {50.0, -60.0}) {
    auto scene = sg::sim::default_stair_scene(2.0, yaw, 3);
    scene.spheres.clear();
    const auto img = sg::testing::render(scene, head, 3);
    const auto obs = sg::stairs::detect_stairs(head.rig, img.left, img.right);
    ASSERT_TRUE(obs.found) << yaw << ": " << obs.reason;
    const auto truth =
        sg::sim::stair_measurement_truth(scene.stairs[0], head.rig.left, head.T_world_left);
    EXPECT_NEAR(obs.combined.yaw_deg, truth.yaw_deg, 0.5) << yaw;
    EXPECT_NEAR(obs.combined.distance_m, truth.distance_m, 0.005 * truth.distance_m) << yaw;
    ASSERT_TRUE(obs.combined.step_height_m);
    EXPECT_NEAR(*obs.combined.step_height_m, 0.10, 0.005) << yaw;
  }
}

// Red is at both ends of OpenCV's hue axis: a low hue above the high one is the range through 0.
// It used to be an empty range: "no region of the stair colour".
TEST(StairDetectorEdgeCases, RedStairWithAHueRangeThroughZero) {
  const auto head = sg::testing::default_head();
  auto scene = sg::sim::default_stair_scene(2.0, 10.0, 3);
  scene.spheres.clear();
  scene.stairs[0].material.albedo_rgb = {0.7, 0.08, 0.1};  // hue ≈ 178 (OpenCV), just below 180
  const auto img = sg::testing::render(scene, head, 4);
  sg::stairs::StairOptions o;
  o.hsv_low = {170, 70, 30};
  o.hsv_high = {10, 255, 255};
  const auto obs = sg::stairs::detect_stairs(head.rig, img.left, img.right, o);
  ASSERT_TRUE(obs.found) << obs.reason;
  const auto truth =
      sg::sim::stair_measurement_truth(scene.stairs[0], head.rig.left, head.T_world_left);
  EXPECT_NEAR(obs.combined.distance_m, truth.distance_m, 0.005 * truth.distance_m);
  EXPECT_NEAR(obs.combined.yaw_deg, truth.yaw_deg, 0.5);
}

// A stair wider than the view (4 m, ends out of view): a side-by-side rig's parallax runs along
// the rows, so the horizontal bands of a riser show none against the floor homography and the
// off-plane check cannot tell the stair from paint. The reason said "lies on the floor plane";
// it now says why it cannot tell, and without the check the stair is measured (partial).
TEST(StairDetectorEdgeCases, StairWiderThanTheViewSaysWhyItIsNotConfirmed) {
  const auto head = sg::testing::default_head();
  auto scene = sg::sim::default_stair_scene(2.0, 0.0, 3);
  scene.spheres.clear();
  scene.stairs[0].width_m = 4.0;
  const auto img = sg::testing::render(scene, head, 5);
  const auto obs = sg::stairs::detect_stairs(head.rig, img.left, img.right);
  EXPECT_FALSE(obs.found);
  EXPECT_NE(obs.reason.find("ends"), std::string::npos) << obs.reason;
  EXPECT_NE(obs.reason.find("out of view"), std::string::npos) << obs.reason;
  sg::stairs::StairOptions o;
  o.require_off_plane = false;
  const auto unchecked = sg::stairs::detect_stairs(head.rig, img.left, img.right, o);
  ASSERT_TRUE(unchecked.found) << unchecked.reason;
  EXPECT_TRUE(unchecked.partial);
  const auto truth =
      sg::sim::stair_measurement_truth(scene.stairs[0], head.rig.left, head.T_world_left);
  EXPECT_NEAR(unchecked.combined.distance_m, truth.distance_m, 0.005 * truth.distance_m);
  EXPECT_NEAR(unchecked.combined.yaw_deg, truth.yaw_deg, 0.5);
}

// A level camera (pitch 0) has the floor point under it on its principal plane: the floor
// homography's h33 is 0, and the floor warp of the off-plane check aborted on its precondition.
TEST(StairDetectorEdgeCases, LevelCamera) {
  const auto head = sg::testing::default_head(0.5, 0.0);
  auto scene = sg::sim::default_stair_scene(2.0, 0.0, 3);
  scene.spheres.clear();
  const auto img = sg::testing::render(scene, head, 6);
  const auto obs = sg::stairs::detect_stairs(head.rig, img.left, img.right);
  ASSERT_TRUE(obs.found) << obs.reason;
  const auto truth =
      sg::sim::stair_measurement_truth(scene.stairs[0], head.rig.left, head.T_world_left);
  EXPECT_NEAR(obs.combined.distance_m, truth.distance_m, 0.005 * truth.distance_m);
  EXPECT_NEAR(obs.combined.yaw_deg, truth.yaw_deg, 0.5);
}

// A near stair in strong perspective (a random scene of the black-box sweep: 1280×720, f 1079 px,
// k1 −0.21, 18.7 cm baseline, camera 0.79 m up; a blue 5-step stair 0.62 m away turned 51°): its
// first riser top converges on the baseline by more than family_angle_tol_deg, so no riser top
// was found ("no riser edge above the baseline"). It points at the baseline's vanishing point.
TEST(StairDetectorEdgeCases, NearStairInStrongPerspective) {
  const sg::testing::ScratchDir dir;  // not a fixed /tmp name: parallel test runs would collide
  const std::filesystem::path file = dir / "near_perspective_stair.json";
  std::ofstream(file)
      << R"json({"rig": {"image_width": 1280, "image_height": 720, "M1": [1079.0, 0, 638.5, 0, 1079.0, 357.1, 0, 0, 1], "D1": [-0.21, 0.01184, 0.0003624, 0.002442, 0], "M2": [1079.0, 0, 638.5, 0, 1079.0, 357.1, 0, 0, 1], "D2": [-0.21, 0.01184, 0.0003624, 0.002442, 0], "R": [1, 0, 0, 0, 1, 0, 0, 0, 1], "T": [-0.1868, 0, 0]}, "camera": {"position_m": [0.0, 0.0, 0.7853], "yaw_deg": 0.0, "pitch_down_deg": 29.09, "roll_deg": 0.0}, "render": {"supersample": 2, "noise_sigma": 1.0, "blur_sigma_px": 0.5, "seed": 0}, "floor": {"enabled": 1, "material": {"albedo_rgb": [0.55, 0.5, 0.45], "texture": "noise", "texture_scale_m": 0.03, "texture_contrast": 0.5}}, "wall": {"normal": [-1.0, 0.0, 0.0], "offset_m": -8.0, "material": {"albedo_rgb": [0.7, 0.7, 0.72], "texture": "noise", "texture_scale_m": 0.08, "texture_contrast": 0.4}}, "stairs": [{"position_m": [0.9996, 0.0, 0.0], "rpy_deg": [0, 0, -51.41], "steps": 5, "rise_m": 0.1503, "tread_m": 0.25, "width_m": 0.8, "top_depth_m": 0.4, "material": {"albedo_rgb": [0.1, 0.2, 0.7], "texture": "solid"}}]})json";
  const auto rendered = sg::sim::render_scene_file(sg::sim::read_scene_file(file));
  sg::stairs::StairOptions o;
  o.hsv_low = {100, 70, 30};
  o.hsv_high = {130, 255, 255};
  const auto obs =
      sg::stairs::detect_stairs(rendered.rig, rendered.images.left, rendered.images.right, o);
  ASSERT_TRUE(obs.found) << obs.reason;
  const auto& t = rendered.truth["stairs"][0]["measurement"];
  EXPECT_NEAR(obs.combined.distance_m, t["distance_m"].get<double>(),
              0.005 * t["distance_m"].get<double>());
  EXPECT_NEAR(obs.combined.yaw_deg, t["yaw_deg"].get<double>(), 0.5);
  ASSERT_TRUE(obs.combined.step_height_m);
  EXPECT_NEAR(*obs.combined.step_height_m, t["step_height_m"].get<double>(), 0.005);
}

// A camera looking straight down has no forward direction on the floor to measure yaw from: the
// floor frame's precondition aborted the process; now an Error that says why.
TEST(StairDetectorEdgeCases, CameraLookingStraightDownIsAnError) {
  auto head = sg::testing::default_head(1.5, 90.0);
  head.rig.ground->normal_left = Eigen::Vector3d(0, 0, -1);  // exactly along the optical axis
  const cv::Mat img(head.rig.left.height, head.rig.left.width, CV_8UC3, cv::Scalar(40, 160, 40));
  try {
    sg::stairs::detect_stairs(head.rig, img, img);
    FAIL() << "no Error";
  } catch (const sg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("straight down"), std::string::npos) << e.what();
  }
}
