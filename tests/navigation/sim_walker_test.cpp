// The simulated walker (sim/walker.hpp): odometry integrates commands, truth drifts by the stated
// error model, limits clamp, the head sits at eye height, seeds reproduce.
#include "stereoguide/sim/walker.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace stereoguide::sim
