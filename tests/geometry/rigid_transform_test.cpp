#include "stereoguide/geometry/rigid_transform.hpp"

#include <gtest/gtest.h>

#include <random>

#include "stereoguide/geometry/poses.hpp"

namespace stereoguide {
namespace {

TEST(RigidTransform, UmeyamaRecoversAKnownMotion) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.3, -1.0, 2.0);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> src, dst;
  for (int i = 0; i < 10; ++i) {
    src.emplace_back(u(rng), u(rng), u(rng));
    dst.push_back(T * src.back());
  }
  const auto fit = fit_rigid_transform(src, dst);
  ASSERT_TRUE(fit);
  EXPECT_LT((fit->T_dst_src.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(fit->rms_m, 1e-12);
}

TEST(RigidTransform, CollinearOrTooFewPointsAreDegenerate) {
  std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  EXPECT_FALSE(fit_rigid_transform(line, line));
  std::vector<Eigen::Vector3d> two{{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(fit_rigid_transform(two, two));
  std::vector<Eigen::Vector3d> nan{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, NAN}};
  EXPECT_FALSE(fit_rigid_transform(nan, nan));
}

TEST(RigidTransform, PaperQuaternionFormulaMatchesEigen) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.3, -0.5, 0.2, 0.7).normalized();
  const Eigen::Matrix3d R = rotation_from_quaternion(q.w(), q.x(), q.y(), q.z());
  EXPECT_LT((R - q.toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_TRUE(is_rotation(R));
}

TEST(RigidTransform, ExpLogRoundTripIncludingNearSingularAngles) {
  for (double angle : {1e-24, 1e-9, 1e-3, 1.0, 3.0, M_PI - 1e-7}) {
    Eigen::Matrix<double, 6, 1> xi;
    xi.head<3>() = Eigen::Vector3d(0.4, -0.2, 1.1);
    xi.tail<3>() = angle * Eigen::Vector3d(0.36, 0.48, 0.8);
    const Eigen::Matrix<double, 6, 1> back = se3_log(se3_exp(xi));
    EXPECT_LT((back - xi).norm(), 1e-6 * std::max(1.0, 1 / (M_PI - angle + 1e-3)))
        << "angle " << angle;
    EXPECT_TRUE(is_rotation(se3_exp(xi).linear(), 1e-12));
  }
}

TEST(RigidTransform, RotationAngleIsAccurateNearZeroAndPi) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (double angle : {1e-10, 0.5, M_PI - 1e-9}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
    EXPECT_NEAR(rotation_angle_between(I, R), angle, 1e-9 * std::max(angle, 1e-6));
  }
}

TEST(RigidTransform, NotARotationIsDetected) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(0, 0) = -1;  // reflection
  EXPECT_FALSE(is_rotation(R));
  R = Eigen::Matrix3d::Identity() * (1 + 1e-4);
  EXPECT_FALSE(is_rotation(R));
}

TEST(Poses, ForwardCameraLooksAlongWorldX) {
  const Eigen::Isometry3d T = T_world_camera_from_angles(Eigen::Vector3d(0, 0, 1.6), 0, 0);
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 0, 1e-15);
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).norm(), 0, 1e-15);
  // Pitched down 30°, yawed 90° left: the optical axis points to +y and down.
  const Eigen::Isometry3d P =
      T_world_camera_from_angles(Eigen::Vector3d(0, 0, 1.6), M_PI / 2, M_PI / 6);
  const Eigen::Vector3d axis = P.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(axis.y(), std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(axis.z(), -std::sin(M_PI / 6), 1e-12);
  EXPECT_TRUE(is_rotation(P.linear(), 1e-12));
}

TEST(Poses, LookAtPointsTheOpticalAxisAtTheTarget) {
  const Eigen::Vector3d eye(0, 0, 1.5), target(2, 1, 0);
  const Eigen::Isometry3d T = T_world_camera_look_at(eye, target);
  const Eigen::Vector3d p_cam = T.inverse() * target;
  EXPECT_NEAR(p_cam.x(), 0, 1e-12);
  EXPECT_NEAR(p_cam.y(), 0, 1e-12);
  EXPECT_GT(p_cam.z(), 0);
  // Image y points away from up: a point above the target appears higher (smaller y).
  EXPECT_LT((T.inverse() * (target + Eigen::Vector3d(0, 0, 0.1))).y(), 0);
}

}  // namespace
}  // namespace stereoguide
