// The simulated walker (sim/walker.hpp): odometry integrates commands, truth drifts by the stated
// error model, limits clamp, the head sits at eye height, seeds reproduce.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "stereoguide/sim/walker.hpp"

namespace stereoguide::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

TEST(SimWalker, ExactModelMakesTruthEqualOdometry) {
  SimWalkerConfig c;
  c.error = {1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  SimWalker w(c);
  for (int i = 0; i < 10; ++i) w.step({0.2, 0.02, 5 * kDeg});
  EXPECT_TRUE(w.T_world_body_true().isApprox(w.T_odom_body(), 1e-12));
}

TEST(SimWalker, SystematicScaleAndTurnBiasAccumulate) {
  SimWalkerConfig c;
  c.error = {1.05, 1.0, 1.0, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0};  // 5 % long, 0.01 rad/step bias
  SimWalker w(c);
  const int n = 20;
  for (int i = 0; i < n; ++i) w.step({0.2, 0, 0});
  EXPECT_NEAR(w.T_odom_body().translation().x(), 4.0, 1e-12);
  const Eigen::Vector3d x_axis = w.T_world_body_true().linear().col(0);
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), n * 0.01, 1e-12);
  // Path length is 5 % longer than commanded.
  double length = 0;
  for (const auto& s : w.executed_steps()) length += s.forward_m;
  EXPECT_NEAR(length, 4.2, 1e-12);
}

TEST(SimWalker, RandomNoiseHasTheStatedSpread) {
  SimWalkerConfig c;
  c.error = {1.0, 1.0, 1.0, 0.0, 0.0, 0.02, 0.001, 0.0, 0.0};
  c.seed = 5;
  SimWalker w(c);
  const int n = 4000;
  double sq = 0;
  for (int i = 0; i < n; ++i) {
    w.step({0.2, 0, 0});
    sq += std::pow(w.executed_steps().back().forward_m - 0.2, 2);
  }
  const double expected = 0.02 * 0.2 + 0.001;
  EXPECT_NEAR(std::sqrt(sq / n), expected, 0.05 * expected);
}

TEST(SimWalker, StepLimitsClampAndOdometryUsesTheClampedCommand) {
  SimWalker w(SimWalkerConfig{});
  const robot::StepCommand c = w.step({1.0, -0.5, 1.0});
  EXPECT_DOUBLE_EQ(c.forward_m, w.step_limits().max_forward_m);
  EXPECT_DOUBLE_EQ(c.lateral_m, -w.step_limits().max_lateral_m);
  EXPECT_DOUBLE_EQ(c.turn_rad, w.step_limits().max_turn_rad);
  EXPECT_TRUE(w.T_odom_body().isApprox(robot::step_transform(c), 1e-12));
}

TEST(SimWalker, HeadAtEyeHeightLookingDownByTiltWithSmallSway) {
  SimWalkerConfig c;
  c.seed = 3;
  SimWalker w(c);
  w.point_head(0.2, 0.6);
  const Eigen::Isometry3d T = w.T_body_camera();
  EXPECT_NEAR(T.translation().z(), 1.6, 1e-12);
  const Eigen::Vector3d optical_axis = T.linear().col(2);
  EXPECT_NEAR(std::asin(-optical_axis.z()), 0.6, 1e-12);
  EXPECT_NEAR(std::atan2(optical_axis.y(), optical_axis.x()), 0.2, 1e-12);
  // The true camera differs from the nominal one by the sway: small but non-zero.
  const Eigen::Isometry3d T_true = w.T_world_camera_true();
  const double angle = Eigen::AngleAxisd(T_true.linear().transpose() * T.linear()).angle();
  EXPECT_GT(angle, 0);
  EXPECT_LT(angle, 10 * c.sway.rotation_sigma_rad);
  // Tilt is clamped to the head limits.
  w.point_head(0, 3.0);
  EXPECT_DOUBLE_EQ(w.head_tilt_rad(), c.head_limits.max_tilt_rad);
}

TEST(SimWalker, SameSeedSameWalk) {
  SimWalkerConfig c;
  c.seed = 42;
  SimWalker a(c), b(c);
  for (int i = 0; i < 15; ++i) {
    a.step({0.2, 0.01, 0.02});
    b.step({0.2, 0.01, 0.02});
  }
  EXPECT_TRUE(a.T_world_body_true().isApprox(b.T_world_body_true(), 0));
  EXPECT_TRUE(a.T_world_camera_true().isApprox(b.T_world_camera_true(), 0));
}

TEST(SimWalker, StepUpRaisesTheBodyAndRemembersWhereItStood) {
  SimWalker w(SimWalkerConfig{});
  w.step({0.2, 0, 0});
  const Eigen::Isometry3d before = w.T_world_body_true();
  w.step_up(0.2, 0.1);
  EXPECT_TRUE(w.stepped_up());
  EXPECT_TRUE(w.T_world_body_before_step_up().isApprox(before, 0));
  EXPECT_NEAR(w.T_world_body_true().translation().z(), 0.1, 1e-12);
}

TEST(SimWalker, LateralDriftAndTurnNoiseHaveTheStatedSizes) {
  SimWalkerConfig c;
  c.error = {1.0, 1.0, 1.0, 0.0, 0.01, 0.0, 0.0, 0.003, 0.004};
  c.seed = 8;
  SimWalker w(c);
  const int n = 4000;
  double lat = 0, lat_sq = 0, turn_sq = 0;
  for (int i = 0; i < n; ++i) {
    w.step({0.2, 0, 0});
    const robot::StepCommand& t = w.executed_steps().back();
    lat += t.lateral_m / n;
    lat_sq += std::pow(t.lateral_m - 0.01 * 0.2, 2) / n;
    turn_sq += t.turn_rad * t.turn_rad / n;
  }
  EXPECT_NEAR(lat, 0.01 * 0.2, 0.0002);  // drift: 1 cm per metre walked
  EXPECT_NEAR(std::sqrt(lat_sq), 0.003, 0.05 * 0.003);
  EXPECT_NEAR(std::sqrt(turn_sq), 0.004, 0.05 * 0.004);
  // Standing still does not drift.
  const Eigen::Isometry3d before = w.T_world_body_true();
  w.step({0, 0, 0});
  EXPECT_TRUE(w.T_world_body_true().isApprox(before, 0));
}

TEST(SimWalker, HeadSwayHasTheStatedSpreadAndIsRedrawnByEveryHeadCommand) {
  SimWalkerConfig c;
  c.seed = 11;
  SimWalker w(c);
  const int n = 3000;
  Eigen::Vector3d rot_sq = Eigen::Vector3d::Zero(), trans_sq = Eigen::Vector3d::Zero();
  Eigen::Isometry3d previous = w.T_world_camera_true();
  int changed = 0;
  for (int i = 0; i < n; ++i) {
    w.point_head(0.1, 0.5);
    // Sway in the camera frame: T_nominal⁻¹ · T_true (the body has not moved).
    const Eigen::Isometry3d T_world_nominal = w.T_world_body_true() * w.T_body_camera();
    const Eigen::Isometry3d sway = T_world_nominal.inverse() * w.T_world_camera_true();
    const Eigen::AngleAxisd aa(sway.linear());
    const Eigen::Vector3d r = aa.angle() * aa.axis();
    rot_sq += r.cwiseProduct(r) / n;
    trans_sq += sway.translation().cwiseProduct(sway.translation()) / n;
    changed += !w.T_world_camera_true().isApprox(previous, 0);
    previous = w.T_world_camera_true();
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(std::sqrt(rot_sq[k]), c.sway.rotation_sigma_rad, 0.06 * c.sway.rotation_sigma_rad)
        << "axis " << k;
    EXPECT_NEAR(std::sqrt(trans_sq[k]), c.sway.translation_sigma_m,
                0.06 * c.sway.translation_sigma_m)
        << "axis " << k;
  }
  EXPECT_EQ(changed, n);
}

TEST(SimWalker, DefaultsDescribeAOnePointEightMetreHumanoid) {
  // Paper A's LOCH is 1.8 m tall; eyes at ≈ 1.6 m, steps ≤ 25 cm, turns ≤ 20° per step, a head that
  // pans ±60° and tilts down to 80°, a few per cent of systematic stride error.
  const SimWalkerConfig c;
  SimWalker w(c);
  EXPECT_DOUBLE_EQ(w.T_body_camera().translation().z(), 1.6);
  EXPECT_DOUBLE_EQ(c.step_limits.max_forward_m, 0.25);
  EXPECT_NEAR(c.step_limits.max_turn_rad, 20 * kDeg, 0.1 * kDeg);
  EXPECT_NEAR(c.head_limits.max_pan_rad, 60 * kDeg, 0.5 * kDeg);
  EXPECT_NEAR(c.head_limits.max_tilt_rad, 80 * kDeg, 0.5 * kDeg);
  EXPECT_GT(c.error.forward_scale, 1.0);
  EXPECT_LT(c.error.forward_scale, 1.1);
  EXPECT_GT(c.error.turn_bias_rad, 0.0);
  EXPECT_GT(c.sway.rotation_sigma_rad, 0.0);
  EXPECT_LT(c.sway.rotation_sigma_rad, 1 * kDeg);
}

}  // namespace
}  // namespace stereoguide::sim
