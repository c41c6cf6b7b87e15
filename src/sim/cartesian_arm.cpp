#include "stereoguide/sim/cartesian_arm.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::sim {

CartesianArm::CartesianArm(const CartesianArmConfig& config, const Eigen::Vector3d& start_base)
    : config_(config),
      rng_(config.seed),
      commanded_(start_base),
      active_target_(start_base),
      position_(start_base) {
  SG_EXPECTS(config.limits.max_speed_mps > 0 && config.limits.max_accel_mps2 > 0 &&
             config.limits.latency_s >= 0);
}

void CartesianArm::teleport(const Eigen::Vector3d& p_base) {
  commanded_ = active_target_ = position_ = p_base;
  velocity_.setZero();
  settle_error_.setZero();
  settle_error_start_.setZero();
  settle_error_goal_.setZero();
  pending_.clear();
}

std::optional<robot::ArmRefusal> CartesianArm::move_to(const Eigen::Vector3d& p_base) {
  if (!p_base.allFinite() || !config_.workspace.contains(p_base))
    return robot::ArmRefusal::outside_workspace;
  commanded_ = p_base;
  pending_.push_back({time_s_ + config_.limits.latency_s, p_base});
  if (config_.limits.latency_s == 0) step(0);
  return std::nullopt;
}

bool CartesianArm::motion_done() const {
  return pending_.empty() && (position_ - active_target_).norm() < 1e-9 && velocity_.norm() < 1e-9;
}

void CartesianArm::advance(double dt_s) {
  SG_EXPECTS(dt_s >= 0);
  // Integrate in sub-steps of at most 1 ms (the motion model is a velocity-tracking controller).
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / 1e-3)));
  for (int i = 0; i < n; ++i) step(dt_s / n);
}

void CartesianArm::step(double dt_s) {
  time_s_ += dt_s;
  while (!pending_.empty() && pending_.front().activate_at_s <= time_s_ + 1e-12) {
    active_target_ = pending_.front().target;
    pending_.pop_front();
    // A new move: its end point carries a fresh repeatability error, blended in along the move.
    settle_error_start_ = settle_error_;
    std::normal_distribution<double> n01(0.0, 1.0);
    for (int k = 0; k < 3; ++k) settle_error_goal_[k] = config_.repeatability_sigma_m * n01(rng_);
    move_length_m_ = (active_target_ - position_).norm();
    if (move_length_m_ < 1e-12) settle_error_ = settle_error_goal_;
  }
  const Eigen::Vector3d to_target = active_target_ - position_;
  const double dist = to_target.norm();
  if (dt_s <= 0) return;
  const double vmax = config_.limits.max_speed_mps, amax = config_.limits.max_accel_mps2;
  // Speed that still allows stopping at the target: v = sqrt(2 a d), capped at vmax.
  Eigen::Vector3d v_des = Eigen::Vector3d::Zero();
  if (dist > 1e-12) v_des = to_target / dist * std::min(vmax, std::sqrt(2 * amax * dist));
  Eigen::Vector3d dv = v_des - velocity_;
  const double dv_max = amax * dt_s;
  if (dv.norm() > dv_max) dv *= dv_max / dv.norm();
  velocity_ += dv;
  Eigen::Vector3d step = velocity_ * dt_s;
  if (step.norm() >= dist || (dist < 1e-7 && velocity_.norm() < amax * dt_s * 2)) {
    position_ = active_target_;
    velocity_.setZero();
  } else {
    position_ += step;
  }
  const double progress =
      move_length_m_ > 1e-12
          ? std::clamp(1.0 - (active_target_ - position_).norm() / move_length_m_, 0.0, 1.0)
          : 1.0;
  settle_error_ = settle_error_start_ + progress * (settle_error_goal_ - settle_error_start_);
}

void CartesianArm::open_gripper() {
  gripper_closed_ = false;
  gripper_ready_at_s_ = time_s_ + config_.gripper_time_s;
}
void CartesianArm::close_gripper() {
  gripper_closed_ = true;
  gripper_ready_at_s_ = time_s_ + config_.gripper_time_s;
}
robot::GripperState CartesianArm::gripper() const {
  if (time_s_ < gripper_ready_at_s_) return robot::GripperState::moving;
  return gripper_closed_ ? robot::GripperState::closed : robot::GripperState::open;
}

}  // namespace stereoguide::sim
