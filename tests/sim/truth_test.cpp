// Ground-truth helpers: stair measurements, occlusion, chessboard corner order, sphere ellipse.
#include "stereoguide/sim/truth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "stereoguide/geometry/poses.hpp"
#include "stereoguide/sim/default_scenes.hpp"

namespace stereoguide::sim {
namespace {

TEST(Truth, StairMeasurementOfTheDefaultScene) {
  const StereoRig rig = humanoid_head_rig();
  const Eigen::Isometry3d T_world_left = humanoid_head_pose();
  for (double yaw_deg : {0.0, 12.0, -20.0}) {
    const Scene scene = default_stair_scene(2.0, yaw_deg);
    const auto m = stair_measurement_truth(scene.stairs[0], rig.left, T_world_left);
    EXPECT_NEAR(m.yaw_deg, yaw_deg, 1e-9);
    // The stair origin is 2 m ahead of the world origin, the camera is at y = 0.045: the
    // perpendicular floor distance to the (yawed) baseline line.
    const double yaw = yaw_deg * M_PI / 180;
    const double expected =
        (Eigen::Vector2d(2.0, -0.045)).dot(Eigen::Vector2d(std::cos(yaw), std::sin(yaw)));
    EXPECT_NEAR(m.distance_m, expected, 1e-12);
    EXPECT_DOUBLE_EQ(m.step_height_m, 0.10);
    // Endpoints: on the floor (ground plane), 0.8 m apart, ordered by image u.
    const GroundPlane g = ground_plane_in_camera(T_world_left);
    EXPECT_NEAR(g.signed_distance_m(m.endpoint_a_left), 0, 1e-12);
    EXPECT_NEAR(g.signed_distance_m(m.endpoint_b_left), 0, 1e-12);
    EXPECT_NEAR((m.endpoint_a_left - m.endpoint_b_left).norm(), 0.8, 1e-12);
    EXPECT_LT(rig.left.project(m.endpoint_a_left).x(), rig.left.project(m.endpoint_b_left).x());
  }
}

TEST(Truth, StairKeyPointsFollowTheStairFrame) {
  Staircase s;
  s.steps = 3;
  s.T_world_stair.translation() = Eigen::Vector3d(2, 0.1, 0);
  const auto k = stair_key_points(s);
  EXPECT_NEAR((k.baseline_left_world - Eigen::Vector3d(2, 0.1 + 0.4, 0)).norm(), 0, 1e-15);
  ASSERT_EQ(k.riser_top_edges_world.size(), 3u);
  EXPECT_NEAR(
      (k.riser_top_edges_world[2].second - Eigen::Vector3d(2 + 2 * 0.25, 0.1 - 0.4, 0.3)).norm(), 0,
      1e-15);
}

TEST(Truth, OcclusionAndImageBounds) {
  const StereoRig rig = humanoid_head_rig();
  const Eigen::Isometry3d T_world_left = humanoid_head_pose();
  Scene scene = default_stair_scene();
  // The bottom edge of the first riser is visible; a point behind the first riser is not.
  const auto k = stair_key_points(scene.stairs[0]);
  EXPECT_TRUE(project_point(scene, rig.left, T_world_left, k.baseline_left_world).visible());
  const Eigen::Vector3d hidden = scene.stairs[0].T_world_stair * Eigen::Vector3d(0.3, 0, 0.02);
  const auto p = project_point(scene, rig.left, T_world_left, hidden);
  EXPECT_TRUE(p.in_image);
  EXPECT_TRUE(p.occluded);
  // Behind the camera: no pixel.
  EXPECT_FALSE(project_point(scene, rig.left, T_world_left, Eigen::Vector3d(-3, 0, 1)).q_px);
}

TEST(Truth, ChessboardCornersInOpenCvOrder) {
  Chessboard b;
  b.cols = 4;
  b.rows = 3;
  b.square_m = 0.05;
  b.T_world_board.translation() = Eigen::Vector3d(1, 2, 3);
  const auto c = chessboard_corners_world(b);
  ASSERT_EQ(c.size(), 12u);
  EXPECT_NEAR((c[1] - Eigen::Vector3d(1.05, 2, 3)).norm(), 0, 1e-15);  // along x first (cols)
  EXPECT_NEAR((c[4] - Eigen::Vector3d(1, 2.05, 3)).norm(), 0, 1e-15);  // then the next row
}

TEST(Truth, SphereEllipseMatchesAFitToItsSilhouette) {
  // Independent check of the conic formula: cv::fitEllipse on the tangent-cone boundary points
  // (pinhole) gives the same centre and axes.
  BrownCamera cam = humanoid_head_rig().left.without_distortion();
  Sphere s;
  s.center_world = Eigen::Vector3d(0.6, 0.3, 1.5);
  s.radius_m = 0.15;
  const SphereView v = sphere_view(s, cam, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(v.ellipse_center_px && v.ellipse_axes_px);
  std::vector<cv::Point2f> pts;
  for (const auto& q : v.silhouette_px)
    pts.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
  const cv::RotatedRect fit = cv::fitEllipse(pts);
  EXPECT_NEAR(fit.center.x, v.ellipse_center_px->x(), 0.01);
  EXPECT_NEAR(fit.center.y, v.ellipse_center_px->y(), 0.01);
  EXPECT_NEAR(std::max(fit.size.width, fit.size.height) / 2, v.ellipse_axes_px->x(), 0.01);
  EXPECT_NEAR(std::min(fit.size.width, fit.size.height) / 2, v.ellipse_axes_px->y(), 0.01);
  EXPECT_GT((*v.ellipse_center_px - *v.center_px).norm(), 1.0);
}

TEST(Truth, PlateCornersAreTheSharpCorners) {
  Plate p;
  p.T_world_plate.translation() = Eigen::Vector3d(1, 0, 0.5);
  const auto c = plate_corners_world(p);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_NEAR((c[2] - Eigen::Vector3d(1 + p.width_m, p.height_m, 0.5)).norm(), 0, 1e-15);
}

TEST(Truth, JsonHasTheDocumentedKeys) {
  const StereoRig rig = humanoid_head_rig();
  Scene scene = default_stair_scene();
  scene.chessboards.push_back(Chessboard{});
  scene.plates.push_back(Plate{});
  const auto j = truth_json(scene, rig, humanoid_head_pose());
  ASSERT_EQ(j["stairs"].size(), 1u);
  EXPECT_TRUE(j["stairs"][0]["baseline"]["left_end"]["left_visible"].get<bool>());
  EXPECT_NEAR(j["stairs"][0]["measurement"]["distance_m"].get<double>(), 2.0, 1e-12);
  EXPECT_EQ(j["chessboards"][0]["corners"].size(), 54u);
  EXPECT_EQ(j["plates"][0]["corners"].size(), 4u);
  EXPECT_TRUE(j["spheres"][0]["left_view"]["ellipse_center_px"].is_array());
  EXPECT_EQ(j["T_world_left"].size(), 4u);
}

// A sphere's centre lies behind the sphere's own surface, which made center.left_visible false
// for every sphere; visible now means: in the image with nothing else in front of the sphere.
TEST(Truth, SphereCentreIsVisibleUnlessSomethingElseHidesTheSphere) {
  const StereoRig rig = humanoid_head_rig();
  const Eigen::Isometry3d T_world_left = humanoid_head_pose();
  Scene scene = default_stair_scene();
  scene.stairs.clear();
  Sphere ball;
  ball.center_world = Eigen::Vector3d(1.5, 0.045, 0.1);
  ball.radius_m = 0.1;
  scene.spheres = {ball};
  const auto seen = truth_json(scene, rig, T_world_left)["spheres"][0]["center"];
  EXPECT_TRUE(seen["left_visible"].get<bool>()) << seen.dump();
  EXPECT_TRUE(seen["right_visible"].get<bool>()) << seen.dump();
  // A box between the left camera and the ball hides it.
  Box wall;
  const Eigen::Vector3d camera = T_world_left.translation();
  wall.T_world_box.translation() = camera + 0.5 * (ball.center_world - camera);
  wall.size_m = Eigen::Vector3d(0.05, 0.3, 0.3);
  scene.boxes = {wall};
  const auto hidden = truth_json(scene, rig, T_world_left)["spheres"][0]["center"];
  EXPECT_FALSE(hidden["left_visible"].get<bool>()) << hidden.dump();
}

// Without an ellipse (sphere behind the camera, or a conic that overflows) there is no angle
// either: null, where it was a 0 that read as data, and never half-NaN pixel pairs.
TEST(Truth, SphereWithoutAnEllipseHasNoAngleAndNoNaN) {
  const StereoRig rig = humanoid_head_rig();
  Scene scene;
  Sphere behind;
  behind.center_world = Eigen::Vector3d(-3, 0, 1.6);
  behind.radius_m = 0.1;
  Sphere far;
  far.center_world = Eigen::Vector3d(1e300, 0, 0);
  far.radius_m = 1e299;
  scene.spheres = {behind, far};
  const auto j = truth_json(scene, rig, humanoid_head_pose());
  for (int k = 0; k < 2; ++k) {
    const auto& v = j["spheres"][k]["left_view"];
    EXPECT_TRUE(v["ellipse_semi_axes_px"].is_null()) << k << v.dump();
    EXPECT_TRUE(v["ellipse_angle_rad"].is_null()) << k << v.dump();
    EXPECT_TRUE(v["ellipse_center_px"].is_null()) << k << v.dump();
  }
}

}  // namespace
}  // namespace stereoguide::sim
