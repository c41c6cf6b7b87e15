#pragma once
// Robot-facing arm interface (DESIGN.md "robot"): a Cartesian end-effector commanded in the robot
// base frame. Implemented by the simulator (sim::CartesianArm) and by real robots; used by the
// hand-eye servo loop (handeye, METHODS B2) and the ball-grasping loop (ball / experiments, A7).
//
// Frames and units: docs/conventions.md. `p_base` is the arm's reference point (tool centre point,
// e.g. the held disk's corner or the gripper centre) in the robot base frame, metres. The base
// frame is the arm's own; the camera-to-base transform is NOT part of this interface.
//
// Time: commands are non-blocking. The arm moves toward its latest commanded target within its
// limits (speed, acceleration, latency); `advance(dt_s)` lets dt_s seconds pass (a simulator
// integrates its model, a real-robot adapter sleeps / waits for the controller) so a loop can
// interleave perception frames and motion. A new command replaces the previous target.

#include <Eigen/Core>
#include <optional>

namespace stereoguide::robot {

// Kinematic limits of the reference point (Cartesian, per axis norm of the motion).
struct ArmLimits {
  double max_speed_mps = 0.5;   // |velocity| limit
  double max_accel_mps2 = 2.0;  // |acceleration| limit
  double latency_s = 0.0;       // delay between a command and the start of its execution
};

// Axis-aligned box of reachable reference-point positions in the base frame (metres).
struct ArmWorkspace {
  Eigen::Vector3d min_base_m = Eigen::Vector3d::Constant(-1.0);
  Eigen::Vector3d max_base_m = Eigen::Vector3d::Constant(1.0);
  [[nodiscard]] bool contains(const Eigen::Vector3d& p_base) const {
    return (p_base.array() >= min_base_m.array()).all() &&
           (p_base.array() <= max_base_m.array()).all();
  }
};

// Why a command was not accepted; an accepted command returns std::nullopt.
enum class ArmRefusal {
  outside_workspace,  // target not in workspace(): the arm does not move, its target is unchanged
  fault,              // arm in a fault state (e-stop, controller error)
};

enum class GripperState { open, closed, moving };

class Arm {
 public:
  virtual ~Arm() = default;

  // Command the reference point to p_base (metres, base frame). Non-blocking. Returns the refusal
  // reason if the command is rejected; then nothing changes.
  [[nodiscard]] virtual std::optional<ArmRefusal> move_to(const Eigen::Vector3d& p_base) = 0;

  // Relative command: target = commanded_position() + delta_base (metres, base frame).
  [[nodiscard]] std::optional<ArmRefusal> move_by(const Eigen::Vector3d& delta_base) {
    return move_to(commanded_position() + delta_base);
  }

  // Latest accepted target (what the controller was told), base frame, metres.
  [[nodiscard]] virtual Eigen::Vector3d commanded_position() const = 0;

  // Position the arm reports for its reference point now (from its own kinematics / encoders),
  // base frame, metres. It lags the command while moving; on a real arm it differs from the true
  // position by the repeatability error, which only an external sensor (the cameras) sees.
  [[nodiscard]] virtual Eigen::Vector3d reported_position() const = 0;

  // True when the last accepted move has finished (settled at its target).
  [[nodiscard]] virtual bool motion_done() const = 0;

  // Let dt_s seconds pass (simulate or wait). dt_s >= 0.
  virtual void advance(double dt_s) = 0;

  // Advance until motion_done() or until timeout_s passes; returns motion_done().
  virtual bool wait_until_done(double timeout_s, double step_s = 0.01) {
    double waited_s = 0.0;
    while (!motion_done() && waited_s < timeout_s) {
      advance(step_s);
      waited_s += step_s;
    }
    return motion_done();
  }

  // Gripper (non-blocking like moves; state goes through `moving`).
  virtual void open_gripper() = 0;
  virtual void close_gripper() = 0;
  [[nodiscard]] virtual GripperState gripper() const = 0;

  [[nodiscard]] virtual ArmLimits limits() const = 0;
  [[nodiscard]] virtual ArmWorkspace workspace() const = 0;
};

}  // namespace stereoguide::robot
