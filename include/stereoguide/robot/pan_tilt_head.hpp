#pragma once
// Robot-facing interface of a stereo head on a pan/tilt neck (DESIGN.md "robot"): one rigid
// stereo pair turned by two joints, as on paper A's humanoid (METHODS A7: "the head pans/tilts so
// the ball stays at the image centre"). Implemented by sim::NeckHead and by real necks; used by
// the ball-grasping loop (ball/grasp_controller.hpp).
//
// Frames and units: docs/conventions.md. Base frame: the robot's (x forward, y left, z up), the
// same frame as the arm's (robot/arm.hpp) on a robot that knows its own kinematics. Joint angles
// follow robot/active_stereo_head.hpp: pan positive turns the optical axis to the left
// (counter-clockwise seen from above), tilt positive turns it up; (0, 0) looks along base +x.
//
// Time: like robot::Arm, commands are non-blocking and `advance(dt_s)` lets time pass. A rate
// command holds until replaced; a position target is approached at up to the rate limit.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "stereoguide/robot/active_stereo_head.hpp"  // robot::PanTilt

namespace stereoguide::robot {

struct PanTiltRate {
  double pan_radps = 0;
  double tilt_radps = 0;
};

struct PanTiltHeadLimits {
  double min_pan_rad = -1.57, max_pan_rad = 1.57;
  double min_tilt_rad = -1.2, max_tilt_rad = 0.5;
  double max_rate_radps = 3.0;     // per joint
  double max_accel_radps2 = 20.0;  // per joint
  [[nodiscard]] PanTilt clamp(const PanTilt& q) const {
    auto clip = [](double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); };
    return {clip(q.pan_rad, min_pan_rad, max_pan_rad),
            clip(q.tilt_rad, min_tilt_rad, max_tilt_rad)};
  }
};

class PanTiltHead {
 public:
  virtual ~PanTiltHead() = default;

  // Joint rates (clamped to ±max_rate_radps; a joint stops at its position limit).
  virtual void command_rate(const PanTiltRate& rate) = 0;
  // Absolute joint target (clamped to the limits), approached within the rate/acceleration limits.
  virtual void command_target(const PanTilt& target) = 0;
  // Joint readings (encoders).
  [[nodiscard]] virtual PanTilt joint_angles() const = 0;
  [[nodiscard]] virtual PanTiltHeadLimits limits() const = 0;
  // Left-camera pose in the base frame from the neck's kinematic model at the given joint angles
  // (OpenCV camera axes): what the robot believes, from its own geometry.
  [[nodiscard]] virtual Eigen::Isometry3d T_base_left(const PanTilt& joints) const = 0;
  // Let dt_s ≥ 0 seconds pass.
  virtual void advance(double dt_s) = 0;
};

// Joint angles (within the limits) that put p_base on the left camera's optical axis, from the
// neck's own kinematics: a few Gauss–Newton steps on the angular image error (atan(x/z),
// atan(y/z)) with the pan/tilt Jacobian's diagonal (pan moves the image by cos(tilt), tilt by 1).
[[nodiscard]] inline PanTilt aim_left_camera_at(const PanTiltHead& head,
                                                const Eigen::Vector3d& p_base, PanTilt q) {
  const PanTiltHeadLimits l = head.limits();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p = head.T_base_left(q).inverse() * p_base;
    if (!(p.z() > 1e-3)) break;
    const double ex = std::atan(p.x() / p.z()), ey = std::atan(p.y() / p.z());
    q = l.clamp({q.pan_rad - ex / std::max(0.3, std::cos(q.tilt_rad)), q.tilt_rad - ey});
    if (std::abs(ex) + std::abs(ey) < 1e-9) break;
  }
  return q;
}

}  // namespace stereoguide::robot
