#pragma once
// Simulated humanoid walker (robot::Walker; issue 6, METHODS A6): steps drift from their commands
// by a systematic error (scale, turn bias, lateral drift) plus random per-step noise, and the head
// sways a little at every step — which is why single measurements taken while walking are noisy
// and why odometry (the commanded steps) drifts away from the truth over a long walk.
//
// Truth model of one step, given the clamped command c (robot/walker.hpp for the step transform):
//   forward = c.forward · forward_scale + N(0, (forward_noise_fraction·|c.forward| +
//   forward_noise_floor_m)²) lateral = c.lateral · lateral_scale + lateral_drift_per_forward ·
//   |c.forward| + N(0, σ_lat²) turn    = c.turn · turn_scale + turn_bias_rad (only when the step
//   moves or turns) + N(0, σ_turn²)
// T_world_body ← T_world_body · step_transform(truth). Odometry integrates c only.
// Head: left camera at eye height, panned about body z and tilted down; after every step and every
// head command a fresh sway (small rotation about all axes and a small translation) is drawn; the
// rendered view uses the swayed pose, the robot's T_body_camera() the nominal one.
//
// Defaults: a 1.8 m humanoid (paper A's LOCH), eye height 1.6 m. All settable; seeded.
#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <vector>

#include "stereoguide/robot/walker.hpp"

namespace stereoguide::sim {

struct WalkerErrorModel {
  double forward_scale = 1.04;  // systematic: steps come out 4 % long
  double lateral_scale = 1.0;
  double turn_scale = 1.0;
  double turn_bias_rad = 0.006;             // ≈ 0.34° per step, counter-clockwise
  double lateral_drift_per_forward = 0.01;  // m of sideways drift per m walked
  double forward_noise_fraction = 0.02;     // random: σ grows with the step length
  double forward_noise_floor_m = 0.001;
  double lateral_noise_m = 0.003;
  double turn_noise_rad = 0.004;  // ≈ 0.23°
};

struct HeadSwayModel {
  double rotation_sigma_rad = 0.004;   // per axis (pitch, roll, yaw of the camera), ≈ 0.23°
  double translation_sigma_m = 0.004;  // per axis
};

struct SimWalkerConfig {
  Eigen::Isometry3d T_world_body_start = Eigen::Isometry3d::Identity();  // planar (z = 0, yaw only)
  double eye_height_m = 1.60;      // left camera centre above the floor
  double camera_forward_m = 0.08;  // left camera centre ahead of the body origin (head at pan 0)
  double camera_left_m = 0.06;     // left camera centre left of the body's mid-plane
  double initial_pan_rad = 0.0;
  double initial_tilt_rad = 0.52;  // ≈ 30° down
  robot::StepLimits step_limits{};
  robot::HeadLimits head_limits{};
  robot::WalkerGeometry geometry{};
  WalkerErrorModel error{};
  HeadSwayModel sway{};
  std::uint64_t seed = 0;
};

class SimWalker final : public robot::Walker {
 public:
  explicit SimWalker(const SimWalkerConfig& config);

  robot::StepCommand step(const robot::StepCommand& command) override;
  void step_up(double forward_m, double rise_m) override;
  Eigen::Isometry3d T_odom_body() const override { return T_odom_body_; }
  void point_head(double pan_rad, double tilt_rad) override;
  double head_pan_rad() const override { return pan_rad_; }
  double head_tilt_rad() const override { return tilt_rad_; }
  Eigen::Isometry3d T_body_camera() const override;
  robot::StepLimits step_limits() const override { return config_.step_limits; }
  robot::HeadLimits head_limits() const override { return config_.head_limits; }
  robot::WalkerGeometry geometry() const override { return config_.geometry; }

  // --- truth (simulator only; a controller never sees these) ---
  // True body pose; after step_up() its z is the rise.
  const Eigen::Isometry3d& T_world_body_true() const { return T_world_body_; }
  // True left-camera pose including the current sway.
  Eigen::Isometry3d T_world_camera_true() const;
  // The true step executed for each command, in order.
  const std::vector<robot::StepCommand>& executed_steps() const { return executed_; }
  int steps_taken() const { return static_cast<int>(executed_.size()); }
  bool stepped_up() const { return stepped_up_; }
  // The body pose just before step_up() (where success is judged).
  const Eigen::Isometry3d& T_world_body_before_step_up() const {
    return T_world_body_before_step_up_;
  }
  const SimWalkerConfig& config() const { return config_; }

 private:
  void draw_sway();

  SimWalkerConfig config_;
  std::mt19937_64 rng_;
  Eigen::Isometry3d T_world_body_;
  Eigen::Isometry3d T_odom_body_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_nominal_swayed_ =
      Eigen::Isometry3d::Identity();  // camera sway (camera frame)
  Eigen::Isometry3d T_world_body_before_step_up_ = Eigen::Isometry3d::Identity();
  double pan_rad_ = 0, tilt_rad_ = 0;
  std::vector<robot::StepCommand> executed_;
  bool stepped_up_ = false;
};

}  // namespace stereoguide::sim
