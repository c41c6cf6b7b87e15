#include "stereoguide/sim/grasping_arm.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::sim {

GraspingArm::GraspingArm(const GraspingArmConfig& config, const Eigen::Vector3d& start_base)
    : config_(config),
      commanded_(start_base),
      motion_(config.limits, start_base),
      gripper_(config.gripper_time_s) {
  SG_EXPECTS(config.max_reach_m > config.min_reach_m && config.gripper_time_s >= 0);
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
  motion_.command(p);
  return std::nullopt;
}

bool GraspingArm::motion_done() const { return motion_.done(); }
void GraspingArm::advance(double dt_s) { motion_.advance(dt_s); }
void GraspingArm::open_gripper() { gripper_.open(motion_.time_s()); }
void GraspingArm::close_gripper() { gripper_.close(motion_.time_s()); }
robot::GripperState GraspingArm::gripper() const { return gripper_.state(motion_.time_s()); }

}  // namespace stereoguide::sim
