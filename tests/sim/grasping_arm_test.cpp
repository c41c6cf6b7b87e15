// sim::GraspingArm: reach, latency, speed and acceleration limits, gripper time.
#include "stereoguide/sim/grasping_arm.hpp"

#include <gtest/gtest.h>

namespace stereoguide::sim {
namespace {

TEST(GraspingArm, RefusesTargetsOutOfReach) {
  GraspingArm arm(GraspingArmConfig{}, Eigen::Vector3d(0.4, 0, 0.9));
  EXPECT_EQ(arm.move_to(Eigen::Vector3d(3.0, 0, 0.9)), robot::ArmRefusal::outside_workspace);
  EXPECT_EQ(arm.move_to(Eigen::Vector3d(0.1, 0.0, 1.05)),
            robot::ArmRefusal::outside_workspace);  // the shoulder
  EXPECT_EQ(arm.commanded_position(), Eigen::Vector3d(0.4, 0, 0.9));
  const Eigen::Vector3d far(1.05, 0.55, 0.65);  // inside the box, beyond max reach
  EXPECT_FALSE(arm.reachable(far));
  EXPECT_TRUE(arm.reachable(arm.nearest_reachable(far)));
}

TEST(GraspingArm, LatencySpeedAndAccelerationLimits) {
  GraspingArmConfig c;
  c.limits = {1.0, 4.0, 0.05};
  GraspingArm arm(c, Eigen::Vector3d(0.3, -0.3, 0.9));
  ASSERT_FALSE(arm.move_to(Eigen::Vector3d(0.9, 0.3, 0.9)));
  arm.advance(0.049);
  EXPECT_LT((arm.reported_position() - Eigen::Vector3d(0.3, -0.3, 0.9)).norm(), 1e-12);  // latency
  arm.advance(0.101);  // 0.1 s of acceleration at 4 m/s²: 0.4 m/s
  EXPECT_NEAR(arm.velocity_mps().norm(), 0.4, 0.01);
  double vmax = 0;
  for (int i = 0; i < 2000 && !arm.motion_done(); ++i) {
    arm.advance(0.001);
    vmax = std::max(vmax, arm.velocity_mps().norm());
  }
  EXPECT_TRUE(arm.motion_done());
  EXPECT_LE(vmax, 1.0 + 1e-9);
  EXPECT_GT(vmax, 0.99);
  EXPECT_LT((arm.reported_position() - Eigen::Vector3d(0.9, 0.3, 0.9)).norm(), 1e-9);
  arm.close_gripper();
  EXPECT_EQ(arm.gripper(), robot::GripperState::moving);
  arm.advance(c.gripper_time_s);
  EXPECT_EQ(arm.gripper(), robot::GripperState::closed);
}

}  // namespace
}  // namespace stereoguide::sim
