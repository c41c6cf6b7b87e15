#pragma once
// Simulated Cartesian arm (robot::Arm): the reference point moves toward its latest target with
// speed and acceleration limits after a command latency (the simulated arms' one motion model,
// sim/arm_motion.hpp); each accepted move
// ends at the target plus a repeatability error (Gaussian, per axis) that the arm itself does not
// know — it reports the commanded kinematics, the true position is only for ground truth.
// Base frame = the simulator's world frame here (x forward, y left, z up; docs/conventions.md).
#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "stereoguide/robot/arm.hpp"
#include "stereoguide/sim/arm_motion.hpp"

namespace stereoguide::sim {

struct CartesianArmConfig {
  robot::ArmLimits limits{.max_speed_mps = 0.5, .max_accel_mps2 = 2.0, .latency_s = 0.0};
  robot::ArmWorkspace workspace;
  double repeatability_sigma_m = 20e-6;  // per axis, 1σ (industrial arms: ±0.02–0.05 mm)
  double gripper_time_s = 0.2;
  std::uint64_t seed = 0;
};

class CartesianArm final : public robot::Arm {
 public:
  CartesianArm(const CartesianArmConfig& config, const Eigen::Vector3d& start_base);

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

  // Ground truth (simulator only): where the reference point really is, including the
  // repeatability error of the current move.
  Eigen::Vector3d true_position() const { return motion_.position() + settle_error_; }
  Eigen::Vector3d velocity_mps() const { return motion_.velocity(); }
  // Put the arm at rest at p_base instantly (trial set-up).
  void teleport(const Eigen::Vector3d& p_base);

 private:
  // The repeatability error: drawn when a move starts, blended in along the move.
  void start_move();
  void blend_settle_error();
  ArmMotionHooks hooks();

  CartesianArmConfig config_;
  std::mt19937_64 rng_;
  Eigen::Vector3d commanded_;
  ArmMotion motion_;
  TimedGripper gripper_;
  Eigen::Vector3d settle_error_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d settle_error_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d settle_error_goal_ = Eigen::Vector3d::Zero();
  double move_length_m_ = 0;
};

}  // namespace stereoguide::sim
