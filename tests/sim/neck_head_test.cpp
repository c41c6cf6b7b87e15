// sim::NeckHead: kinematics (pan left, tilt up, looking along +x at zero), joint/rate/acceleration
// limits.
#include "stereoguide/sim/neck_head.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace stereoguide::sim {
namespace {

TEST(NeckHead, KinematicsFollowTheJointConventions) {
  NeckHead head(NeckHeadConfig{});
  const Eigen::Vector3d z0 = head.T_base_left({0, 0}).linear().col(2);
  EXPECT_LT((z0 - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  const Eigen::Vector3d z_pan = head.T_base_left({0.3, 0}).linear().col(2);
  EXPECT_NEAR(std::atan2(z_pan.y(), z_pan.x()), 0.3, 1e-12);  // pan + turns left
  const Eigen::Vector3d z_tilt = head.T_base_left({0, -0.4}).linear().col(2);
  EXPECT_NEAR(std::asin(z_tilt.z()), -0.4, 1e-12);  // tilt − looks down
  // The left camera sits half a baseline to the left of the neck.
  EXPECT_NEAR(head.T_base_left({0, 0}).translation().y(), 0.05, 1e-12);
}

TEST(NeckHead, RateAccelerationAndJointLimits) {
  NeckHeadConfig c;
  c.limits.max_rate_radps = 2.0;
  c.limits.max_accel_radps2 = 10.0;
  c.limits.max_pan_rad = 1.0;
  NeckHead head(c);
  head.command_rate({100.0, 0.0});  // clamped to 2 rad/s
  head.advance(0.1);                // accelerating: 10 rad/s² · 0.1 s = 1 rad/s
  EXPECT_NEAR(head.joint_rates().pan_radps, 1.0, 1e-9);
  head.advance(0.2);
  EXPECT_NEAR(head.joint_rates().pan_radps, 2.0, 1e-9);
  head.advance(2.0);  // runs into the limit and stops there
  EXPECT_DOUBLE_EQ(head.joint_angles().pan_rad, 1.0);
  head.command_target({-0.5, 0.2});
  head.advance(3.0);
  EXPECT_NEAR(head.joint_angles().pan_rad, -0.5, 1e-3);
  EXPECT_NEAR(head.joint_angles().tilt_rad, 0.2, 1e-3);
}

}  // namespace
}  // namespace stereoguide::sim
