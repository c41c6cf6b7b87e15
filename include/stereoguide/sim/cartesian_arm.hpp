#pragma once
// Simulated Cartesian arm (robot::Arm): the reference point moves on straight lines toward its
// latest target with speed and acceleration limits after a command latency; each accepted move
// ends at the target plus a repeatability error (Gaussian, per axis) that the arm itself does not
// know — it reports the commanded kinematics, the true position is only for ground truth.
// Base frame = the simulator's world frame here (x forward, y left, z up; docs/conventions.md).
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <random>

#include "stereoguide/robot/arm.hpp"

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
  Eigen::Vector3d reported_position() const override { return position_; }
  bool motion_done() const override;
  void advance(double dt_s) override;
  void open_gripper() override;
  void close_gripper() override;
  robot::GripperState gripper() const override;
  robot::ArmLimits limits() const override { return config_.limits; }
  robot::ArmWorkspace workspace() const override { return config_.workspace; }

  // Ground truth (simulator only): where the reference point really is, including the
  // repeatability error of the current move.
  Eigen::Vector3d true_position() const { return position_ + settle_error_; }
  Eigen::Vector3d velocity_mps() const { return velocity_; }
  // Put the arm at rest at p_base instantly (trial set-up).
  void teleport(const Eigen::Vector3d& p_base);

 private:
  struct Pending {
    double activate_at_s;
    Eigen::Vector3d target;
  };
  void step(double dt_s);

  CartesianArmConfig config_;
  std::mt19937_64 rng_;
  double time_s_ = 0;
  Eigen::Vector3d commanded_;
  Eigen::Vector3d active_target_;
  Eigen::Vector3d position_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d settle_error_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d settle_error_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d settle_error_goal_ = Eigen::Vector3d::Zero();
  double move_length_m_ = 0;
  std::deque<Pending> pending_;
  bool gripper_closed_ = false;
  double gripper_ready_at_s_ = 0;
};

}  // namespace stereoguide::sim
