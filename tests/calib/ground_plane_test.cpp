// Ground plane from kinematics and from a board on the floor (board case on synthetic corners).
#include "stereoguide/calib/ground_plane.hpp"

#include <gtest/gtest.h>

#include "stereoguide/geometry/poses.hpp"
#include "stereoguide/sim/default_scenes.hpp"

namespace stereoguide::calib {
namespace {

// The expected failure is a value with its reason, never a plane: no board in either view.
TEST(GroundFromBoard, NoBoardInViewIsNotFoundNamingBothImages) {
  const StereoRig rig = sim::humanoid_head_rig();
  const cv::Mat grey(rig.image_size(), CV_8UC3, cv::Scalar(128, 128, 128));
  const auto g = ground_from_board(rig, grey, grey, BoardSpec{});
  ASSERT_FALSE(g);
  EXPECT_EQ(g.reason(), FailureKind::not_found);
  EXPECT_EQ(g.message(), "board 9x6 not found in the left and right image");
}

TEST(GroundFromKinematics, LevelCameraSeesFloorBelow) {
  const GroundPlane g = ground_from_kinematics(1.5, 0.0);
  // Camera y points down: the floor normal toward the camera is −y, d = height.
  EXPECT_LT((g.normal_left - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(g.d_m, 1.5);
  EXPECT_NEAR(g.signed_distance_m(Eigen::Vector3d(0, 1.5, 3)), 0, 1e-12);  // a floor point
}

TEST(GroundFromKinematics, PitchedCameraRayHitsFloorWhereGeometrySays) {
  const double h = 1.2, pitch = 30 * M_PI / 180;
  const GroundPlane g = ground_from_kinematics(h, pitch, 0.05);
  EXPECT_NEAR(g.normal_left.norm(), 1, 1e-12);
  // Optical axis hits the floor at distance h / sin(pitch) along the ray.
  const Eigen::Vector3d p_left = Eigen::Vector3d::UnitZ() * (h / std::sin(pitch));
  EXPECT_NEAR(g.signed_distance_m(p_left), 0, 1e-9);
  EXPECT_NEAR(g.signed_distance_m(Eigen::Vector3d::Zero()), h, 1e-12);
}

}  // namespace
}  // namespace stereoguide::calib
