#include "stereoguide/geometry/plane_homography.hpp"

#include <gtest/gtest.h>

#include "geometry/test_rigs.hpp"

namespace stereoguide {
namespace {

using testing::humanoid_rig;

TEST(PlaneHomography, FloorFrameIsOnThePlaneWithNormalUp) {
  const StereoRig rig = humanoid_rig();
  const Eigen::Isometry3d T = T_left_floor(*rig.ground);
  EXPECT_NEAR(rig.ground->signed_distance_m(T.translation()), 0, 1e-12);
  EXPECT_NEAR((T.linear().col(2) - rig.ground->normal_left).norm(), 0, 1e-12);
  EXPECT_NEAR(T.linear().determinant(), 1, 1e-12);
  // x is forward: the optical axis projected on the floor.
  EXPECT_GT(T.linear().col(0).z(), 0.8);
  // The camera is d above the floor origin.
  EXPECT_NEAR((T.inverse() * Eigen::Vector3d::Zero()).z(), 1.6, 1e-12);
}

TEST(PlaneHomography, FloorPointsProjectThroughHAsThroughThePinhole) {
  const StereoRig rig = humanoid_rig();
  const FloorHomographies h = floor_homographies(rig);
  const BrownCamera ideal_l = rig.left.without_distortion(),
                    ideal_r = rig.right.without_distortion();
  for (double X : {1.0, 2.0, 3.5})
    for (double Y : {-1.0, 0.0, 0.7}) {
      const Eigen::Vector3d p_left = h.T_left_floor * Eigen::Vector3d(X, Y, 0);
      const Eigen::Vector2d ql = ideal_l.project(p_left);
      const Eigen::Vector2d qr = ideal_r.project(rig.T_right_left * p_left);
      EXPECT_NEAR((*apply_homography(h.H_left, {X, Y}) - ql).norm(), 0, 1e-9);
      EXPECT_NEAR((*apply_homography(h.H_right, {X, Y}) - qr).norm(), 0, 1e-9);
      EXPECT_NEAR((*apply_homography(h.H_right_to_left, qr) - ql).norm(), 0, 1e-8);
    }
}

TEST(PlaneHomography, KrtFormAgreesWithClassicPlaneInducedHomography) {
  const StereoRig rig = humanoid_rig();
  const Eigen::Matrix3d H_rl = floor_homographies(rig).H_right_to_left;
  const Eigen::Matrix3d H_lr =
      plane_induced_homography_left_to_right(rig, rig.ground->normal_left, rig.ground->d_m);
  Eigen::Matrix3d product = H_rl * H_lr;
  product /= product(2, 2);
  EXPECT_LT((product - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(PlaneHomography, FloorConstraintRecoversAFloorPointFromOneDistortedPixel) {
  const StereoRig rig = humanoid_rig();
  const Eigen::Isometry3d T = T_left_floor(*rig.ground);
  const Eigen::Vector3d p_left = T * Eigen::Vector3d(2.3, -0.4, 0);
  const auto p = floor_point_from_left_pixel(rig, rig.left.project(p_left));
  ASSERT_TRUE(p);
  EXPECT_NEAR((*p - p_left).norm(), 0, 1e-9);
}

TEST(PlaneHomography, RayAboveTheHorizonMissesTheFloor) {
  const StereoRig rig = humanoid_rig();
  // Straight down hits the floor d below; straight up (along n) and parallel to it do not.
  const auto below = intersect_ray_plane(Eigen::Vector3d::Zero(), -rig.ground->normal_left,
                                         rig.ground->normal_left, rig.ground->d_m);
  ASSERT_TRUE(below);
  EXPECT_NEAR(below->norm(), rig.ground->d_m, 1e-12);
  EXPECT_FALSE(intersect_ray_plane(Eigen::Vector3d::Zero(), rig.ground->normal_left,
                                   rig.ground->normal_left, rig.ground->d_m));
  EXPECT_FALSE(intersect_ray_plane(Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d(1, 0, 0).cross(rig.ground->normal_left),
                                   rig.ground->normal_left, rig.ground->d_m));
}

}  // namespace
}  // namespace stereoguide
