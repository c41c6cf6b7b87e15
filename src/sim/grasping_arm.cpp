#include "stereoguide/sim/grasping_arm.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::sim {

GraspingArm::GraspingArm(const GraspingArmConfig& config, const Eigen::Vector3d& start_base)
    : config_(config), commanded_(start_base), active_target_(start_base), position_(start_base) {
  SG_EXPECTS(config.limits.max_speed_mps > 0 && config.limits.max_accel_mps2 > 0 &&
             config.limits.latency_s >= 0 && config.max_reach_m > config.min_reach_m &&
             config.gripper_time_s >= 0);
}

bool GraspingArm::reachable(const Eigen::Vector3d& p) const {
  const double r = (p - config_.shoulder_m).norm();
  return p.allFinite() && config_.workspace.contains(p) && r >= config_.min_reach_m &&
         r <= config_.max_reach_m;
}

Eigen::Vector3d GraspingArm::nearest_reachable(const Eigen::Vector3d& p) const {
  Eigen::Vector3d d = p - config_.shoulder_m;
  const double r = d.norm();
  if (r > config_.max_reach_m) d *= (config_.max_reach_m - 1e-6) / r;
  if (r < config_.min_reach_m && r > 0) d *= (config_.min_reach_m + 1e-6) / r;
  Eigen::Vector3d q = config_.shoulder_m + d;
  q = q.cwiseMax(config_.workspace.min_base_m).cwiseMin(config_.workspace.max_base_m);
  // Clamping into the box can only move q toward the shoulder's side of a convex box; if that left
  // the reach shell (a corner of the box beyond max reach), pull it back along the shoulder ray.
  const double rq = (q - config_.shoulder_m).norm();
  if (rq > config_.max_reach_m)
    q = config_.shoulder_m + (q - config_.shoulder_m) * ((config_.max_reach_m - 1e-6) / rq);
  return q;
}

std::optional<robot::ArmRefusal> GraspingArm::move_to(const Eigen::Vector3d& p) {
  if (!reachable(p)) return robot::ArmRefusal::outside_workspace;
  commanded_ = p;
  pending_.push_back({time_s_ + config_.limits.latency_s, p});
  if (config_.limits.latency_s == 0) step(0);
  return std::nullopt;
}

bool GraspingArm::motion_done() const {
  return pending_.empty() && (position_ - active_target_).norm() < 1e-9 && velocity_.norm() < 1e-9;
}

void GraspingArm::advance(double dt_s) {
  SG_EXPECTS(dt_s >= 0);
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / 1e-3)));
  for (int i = 0; i < n; ++i) step(dt_s / n);
}

void GraspingArm::step(double h) {
  time_s_ += h;
  while (!pending_.empty() && pending_.front().activate_at_s <= time_s_ + 1e-12) {
    active_target_ = pending_.front().target;
    pending_.pop_front();
  }
  if (h <= 0) return;
  const double vmax = config_.limits.max_speed_mps, amax = config_.limits.max_accel_mps2;
  const Eigen::Vector3d e = active_target_ - position_;
  const double dist = e.norm();
  Eigen::Vector3d v_des = Eigen::Vector3d::Zero();
  if (dist > 1e-12) v_des = e / dist * std::min(vmax, std::sqrt(2 * amax * dist));
  Eigen::Vector3d dv = v_des - velocity_;
  if (dv.norm() > amax * h) dv *= amax * h / dv.norm();
  velocity_ += dv;
  const Eigen::Vector3d s = velocity_ * h;
  if (s.norm() >= dist && v_des.norm() <= amax * h * 2) {  // arrived: settle exactly
    position_ = active_target_;
    velocity_.setZero();
  } else {
    position_ += s;
  }
}

void GraspingArm::open_gripper() {
  closed_ = false;
  gripper_ready_at_s_ = time_s_ + config_.gripper_time_s;
}

void GraspingArm::close_gripper() {
  closed_ = true;
  gripper_ready_at_s_ = time_s_ + config_.gripper_time_s;
}

robot::GripperState GraspingArm::gripper() const {
  if (time_s_ < gripper_ready_at_s_ - 1e-9) return robot::GripperState::moving;
  return closed_ ? robot::GripperState::closed : robot::GripperState::open;
}

}  // namespace stereoguide::sim
