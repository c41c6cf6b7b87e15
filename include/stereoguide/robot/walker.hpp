#pragma once
// Robot-facing walker interface (DESIGN.md "robot"): a legged robot that executes discrete step
// commands and carries a pan/tilt stereo head. Implemented by the simulator (sim::SimWalker) and by
// real robots; used by the stair-approach controller (navigation, METHODS A5–A6).
//
// Frames (docs/conventions.md, REP-103):
//  - body: origin on the floor midway between the feet, x forward, y left, z up;
//  - odom: the body frame at start-up, advanced by the COMMANDED steps only (dead reckoning). A
//    real walker's steps drift, so the true body pose differs from T_odom_body(); only an external
//    sensor (the cameras) sees the difference;
//  - camera: the LEFT camera of the head, OpenCV axes (x right, y down, z forward).
//
// A step (forward_m, lateral_m, turn_rad) moves the body by (forward, lateral) in its current frame
// and turns it by turn_rad about z:  T_odom_body ← T_odom_body · T_prev_next,
//   T_prev_next = [R_z(turn) | (forward, lateral, 0)].
#include <Eigen/Geometry>

namespace stereoguide::robot {

struct StepCommand {
  double forward_m = 0;  // + forward
  double lateral_m = 0;  // + to the left
  double turn_rad = 0;   // + counter-clockwise seen from above
};

// T_prev_next of one step (see the file comment).
inline Eigen::Isometry3d step_transform(const StepCommand& step) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(step.turn_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(step.forward_m, step.lateral_m, 0);
  return T;
}

// Largest step the walker accepts; commands beyond are clamped per component.
struct StepLimits {
  double max_forward_m = 0.25;
  double max_backward_m = 0.10;
  double max_lateral_m = 0.10;
  double max_turn_rad = 0.35;  // ≈ 20°

  [[nodiscard]] StepCommand clamp(const StepCommand& s) const;
};

// The head's pan (about body z, + left) and tilt (+ looking down) range, radians.
struct HeadLimits {
  double max_pan_rad = 1.05;   // ±60°
  double min_tilt_rad = 0.0;   // horizontal
  double max_tilt_rad = 1.40;  // ≈ 80° down: the robot can look at its own toes
};

// Fixed geometry of the robot that a controller needs.
struct WalkerGeometry {
  double toe_forward_m = 0.12;  // from the body origin forward to the toe tips (feet together)
  double foot_width_m = 0.30;   // both feet side by side
};

class Walker {
 public:
  virtual ~Walker() = default;

  // Execute one step (blocking until the foot is down). The command is clamped to limits(); the
  // clamped command is returned and is what odometry integrates.
  virtual StepCommand step(const StepCommand& command) = 0;

  // Step onto a platform whose riser is ahead: forward_m of horizontal motion, rise_m up. The
  // walker executes it open loop; afterwards the robot stands on the step (no further steps are
  // part of this interface's contract).
  virtual void step_up(double forward_m, double rise_m) = 0;

  // Dead-reckoned body pose: the composition of all commanded (clamped) steps since start-up.
  [[nodiscard]] virtual Eigen::Isometry3d T_odom_body() const = 0;

  // Point the head; values are clamped to head_limits(). Returns immediately; the next
  // T_body_camera() reflects it.
  virtual void point_head(double pan_rad, double tilt_rad) = 0;
  [[nodiscard]] virtual double head_pan_rad() const = 0;
  [[nodiscard]] virtual double head_tilt_rad() const = 0;

  // Left-camera pose in the body frame from the head's kinematics (nominal: what the robot
  // believes; a swaying head differs from it by a small unknown motion).
  [[nodiscard]] virtual Eigen::Isometry3d T_body_camera() const = 0;

  [[nodiscard]] virtual StepLimits step_limits() const = 0;
  [[nodiscard]] virtual HeadLimits head_limits() const = 0;
  [[nodiscard]] virtual WalkerGeometry geometry() const = 0;
};

inline StepCommand StepLimits::clamp(const StepCommand& s) const {
  auto clip = [](double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); };
  return {clip(s.forward_m, -max_backward_m, max_forward_m),
          clip(s.lateral_m, -max_lateral_m, max_lateral_m),
          clip(s.turn_rad, -max_turn_rad, max_turn_rad)};
}

}  // namespace stereoguide::robot
