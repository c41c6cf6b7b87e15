#include "stereoguide/sim/arm_motion.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::sim {

ArmMotion::ArmMotion(const robot::ArmLimits& limits, const Eigen::Vector3d& start)
    : limits_(limits), active_target_(start), position_(start) {
  SG_EXPECTS(limits.max_speed_mps > 0 && limits.max_accel_mps2 > 0 && limits.latency_s >= 0);
}

void ArmMotion::command(const Eigen::Vector3d& target, const ArmMotionHooks& hooks) {
  pending_.push_back({time_s_ + limits_.latency_s, target});
  if (limits_.latency_s == 0) step(0, hooks);
}

bool ArmMotion::done() const {
  return pending_.empty() && (position_ - active_target_).norm() < 1e-9 && velocity_.norm() < 1e-9;
}

void ArmMotion::teleport(const Eigen::Vector3d& p) {
  active_target_ = position_ = p;
  velocity_.setZero();
  pending_.clear();
}

void ArmMotion::advance(double dt_s, const ArmMotionHooks& hooks) {
  SG_EXPECTS(dt_s >= 0);
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / 1e-3)));
  for (int i = 0; i < n; ++i) step(dt_s / n, hooks);
}

void ArmMotion::step(double h, const ArmMotionHooks& hooks) {
  time_s_ += h;
  while (!pending_.empty() && pending_.front().activate_at_s <= time_s_ + 1e-12) {
    active_target_ = pending_.front().target;
    pending_.pop_front();
    if (hooks.on_activate) hooks.on_activate();
  }
  if (h <= 0) return;
  const double vmax = limits_.max_speed_mps, amax = limits_.max_accel_mps2;
  const Eigen::Vector3d e = active_target_ - position_;
  const double dist = e.norm();
  Eigen::Vector3d v_des = Eigen::Vector3d::Zero();
  if (dist > 1e-12) v_des = e / dist * std::min(vmax, std::sqrt(2 * amax * dist));
  Eigen::Vector3d dv = v_des - velocity_;
  if (dv.norm() > amax * h) dv *= amax * h / dv.norm();
  velocity_ += dv;
  const Eigen::Vector3d s = velocity_ * h;
  const double stopping_speed = 2 * amax * h;
  if ((s.norm() >= dist && v_des.norm() <= stopping_speed) ||
      (dist < 1e-7 && velocity_.norm() < stopping_speed)) {
    position_ = active_target_;
    velocity_.setZero();
  } else {
    position_ += s;
  }
  if (hooks.after_step) hooks.after_step();
}

void TimedGripper::open(double now_s) {
  closed_ = false;
  ready_at_s_ = now_s + duration_s_;
}

void TimedGripper::close(double now_s) {
  closed_ = true;
  ready_at_s_ = now_s + duration_s_;
}

robot::GripperState TimedGripper::state(double now_s) const {
  if (now_s < ready_at_s_ - 1e-9) return robot::GripperState::moving;
  return closed_ ? robot::GripperState::closed : robot::GripperState::open;
}

}  // namespace stereoguide::sim
