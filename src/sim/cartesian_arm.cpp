#include "stereoguide/sim/cartesian_arm.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::sim {

CartesianArm::CartesianArm(const CartesianArmConfig& config, const Eigen::Vector3d& start_base)
    : config_(config),
      rng_(config.seed),
      commanded_(start_base),
      motion_(config.limits, start_base),
      gripper_(config.gripper_time_s) {}

void CartesianArm::teleport(const Eigen::Vector3d& p_base) {
  commanded_ = p_base;
  motion_.teleport(p_base);
  settle_error_.setZero();
  settle_error_start_.setZero();
  settle_error_goal_.setZero();
}

ArmMotionHooks CartesianArm::hooks() {
  return {.on_activate = [this] { start_move(); }, .after_step = [this] { blend_settle_error(); }};
}

std::optional<robot::ArmRefusal> CartesianArm::move_to(const Eigen::Vector3d& p_base) {
  if (!p_base.allFinite() || !config_.workspace.contains(p_base))
    return robot::ArmRefusal::outside_workspace;
  commanded_ = p_base;
  motion_.command(p_base, hooks());
  return std::nullopt;
}

bool CartesianArm::motion_done() const { return motion_.done(); }
void CartesianArm::advance(double dt_s) { motion_.advance(dt_s, hooks()); }

void CartesianArm::start_move() {
  settle_error_start_ = settle_error_;
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int k = 0; k < 3; ++k) settle_error_goal_[k] = config_.repeatability_sigma_m * n01(rng_);
  move_length_m_ = (motion_.active_target() - motion_.position()).norm();
  if (move_length_m_ < 1e-12) settle_error_ = settle_error_goal_;
}

void CartesianArm::blend_settle_error() {
  const double progress =
      move_length_m_ > 1e-12
          ? std::clamp(1.0 - (motion_.active_target() - motion_.position()).norm() / move_length_m_,
                       0.0, 1.0)
          : 1.0;
  settle_error_ = settle_error_start_ + progress * (settle_error_goal_ - settle_error_start_);
}

void CartesianArm::open_gripper() { gripper_.open(motion_.time_s()); }
void CartesianArm::close_gripper() { gripper_.close(motion_.time_s()); }
robot::GripperState CartesianArm::gripper() const { return gripper_.state(motion_.time_s()); }

}  // namespace stereoguide::sim
