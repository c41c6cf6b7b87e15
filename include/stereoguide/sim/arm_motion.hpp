#pragma once
// The simulated arms' one motion model (CartesianArm for the hand-eye loop, GraspingArm for the
// ball grasp): a commanded target becomes active after the command latency, and the reference
// point's velocity tracks
//   v_des = (target − p)/|target − p| · min(v_max, √(2 a_max |target − p|))
// (the fastest approach that still stops at the target) with |dv/dt| ≤ a_max, in sub-steps of at
// most 1 ms. Retargeting while moving (a moving intercept point) keeps the current velocity: only
// the acceleration limit shapes the turn. The point settles exactly on the target when the next
// sub-step would reach it at a stopping speed, or when it is within 0.1 µm and nearly at rest.
#include <Eigen/Core>
#include <deque>
#include <functional>

#include "stereoguide/robot/arm.hpp"

namespace stereoguide::sim {

struct ArmMotionHooks {
  // A queued command became the active target (before the sub-step that follows moves the point).
  std::function<void()> on_activate;
  // After each sub-step's motion.
  std::function<void()> after_step;
};

class ArmMotion {
 public:
  // Precondition: positive speed and acceleration limits, non-negative latency.
  ArmMotion(const robot::ArmLimits& limits, const Eigen::Vector3d& start);

  // Active latency_s from now; with no latency at once.
  void command(const Eigen::Vector3d& target, const ArmMotionHooks& hooks = {});
  // Precondition: dt_s ≥ 0.
  void advance(double dt_s, const ArmMotionHooks& hooks = {});
  // No command queued, at the active target, at rest.
  bool done() const;
  // At rest at p instantly, nothing queued (trial set-up).
  void teleport(const Eigen::Vector3d& p);

  double time_s() const { return time_s_; }
  const Eigen::Vector3d& position() const { return position_; }
  const Eigen::Vector3d& velocity() const { return velocity_; }
  const Eigen::Vector3d& active_target() const { return active_target_; }

 private:
  struct Pending {
    double activate_at_s;
    Eigen::Vector3d target;
  };
  void step(double h, const ArmMotionHooks& hooks);

  robot::ArmLimits limits_;
  double time_s_ = 0;
  Eigen::Vector3d active_target_, position_;
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  std::deque<Pending> pending_;
};

// A gripper that takes `duration_s` to open or close.
class TimedGripper {
 public:
  explicit TimedGripper(double duration_s) : duration_s_(duration_s) {}
  void open(double now_s);
  void close(double now_s);
  robot::GripperState state(double now_s) const;

 private:
  double duration_s_;
  bool closed_ = false;
  double ready_at_s_ = 0;
};

}  // namespace stereoguide::sim
