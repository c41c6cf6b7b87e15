#pragma once
// Simulated arm for the ball-grasping loop (robot::Arm; METHODS A7, issue 5): a kinematic model
// of the hand (gripper centre) with reach, speed and acceleration limits, command latency and a
// gripper that takes gripper_time_s to close. Base frame = the simulator's world frame here.
//
// Reach: targets must lie inside the box `workspace` AND within [min_reach_m, max_reach_m] of the
// shoulder; others are refused (robot::ArmRefusal::outside_workspace) and change nothing.
// Motion: the simulated arms' one model (sim/arm_motion.hpp), retargeted every frame toward a
// moving intercept point. It has no repeatability error, so the reported position is the true
// one; the ball does not react to the hand (no contact model).
#include <Eigen/Core>

#include "stereoguide/robot/arm.hpp"
#include "stereoguide/sim/arm_motion.hpp"

namespace stereoguide::sim {

struct GraspingArmConfig {
  robot::ArmLimits limits{.max_speed_mps = 1.0,
                          .max_accel_mps2 = 4.0,
                          .latency_s = 0.05};  // 1 m/s, 4 m/s², 50 ms latency
  robot::ArmWorkspace workspace{Eigen::Vector3d(0.15, -0.6, 0.6), Eigen::Vector3d(1.1, 0.6, 1.4)};
  Eigen::Vector3d shoulder_m{0.1, 0.0, 1.05};
  double min_reach_m = 0.15, max_reach_m = 1.05;
  double gripper_time_s = 0.1;
};

class GraspingArm final : public robot::Arm {
 public:
  GraspingArm(const GraspingArmConfig& config, const Eigen::Vector3d& start_base);

  std::optional<robot::ArmRefusal> move_to(const Eigen::Vector3d& p_base) override;
  Eigen::Vector3d commanded_position() const override { return commanded_; }
  Eigen::Vector3d reported_position() const override { return motion_.position(); }
  bool motion_done() const override;
  void advance(double dt_s) override;
  void open_gripper() override;
  void close_gripper() override;
  robot::GripperState gripper() const override;
  robot::ArmLimits limits() const override { return config_.limits; }
  robot::ArmWorkspace workspace() const override { return config_.workspace; }

  // Whether p_base is reachable (box and reach shell).
  bool reachable(const Eigen::Vector3d& p_base) const;
  // The reachable point nearest to p_base along the segment from the shoulder (then clamped into
  // the box): what a controller aims at when the ball is out of reach.
  Eigen::Vector3d nearest_reachable(const Eigen::Vector3d& p_base) const;
  // Simulator only.
  Eigen::Vector3d velocity_mps() const { return motion_.velocity(); }
  double time_s() const { return motion_.time_s(); }

 private:
  GraspingArmConfig config_;
  Eigen::Vector3d commanded_;
  ArmMotion motion_;
  TimedGripper gripper_;
};

}  // namespace stereoguide::sim
