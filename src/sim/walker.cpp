#include "stereoguide/sim/walker.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/poses.hpp"

namespace stereoguide::sim {

SimWalker::SimWalker(const SimWalkerConfig& config)
    : config_(config), rng_(config.seed), T_world_body_(config.T_world_body_start) {
  SG_EXPECTS(config.eye_height_m > 0);
  point_head(config.initial_pan_rad, config.initial_tilt_rad);
}

void SimWalker::draw_sway() {
  std::normal_distribution<double> rot(0.0, config_.sway.rotation_sigma_rad);
  std::normal_distribution<double> trans(0.0, config_.sway.translation_sigma_m);
  const Eigen::Vector3d w(rot(rng_), rot(rng_), rot(rng_));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (w.norm() > 0) T.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(trans(rng_), trans(rng_), trans(rng_));
  T_nominal_swayed_ = T;
}

robot::StepCommand SimWalker::step(const robot::StepCommand& command) {
  SG_EXPECTS(!stepped_up_);
  const robot::StepCommand c = config_.step_limits.clamp(command);
  const WalkerErrorModel& e = config_.error;
  std::normal_distribution<double> unit(0.0, 1.0);
  const bool moves =
      std::abs(c.forward_m) > 0 || std::abs(c.lateral_m) > 0 || std::abs(c.turn_rad) > 0;
  robot::StepCommand truth;
  truth.forward_m =
      c.forward_m * e.forward_scale +
      unit(rng_) * (e.forward_noise_fraction * std::abs(c.forward_m) + e.forward_noise_floor_m);
  truth.lateral_m = c.lateral_m * e.lateral_scale +
                    e.lateral_drift_per_forward * std::abs(c.forward_m) +
                    unit(rng_) * e.lateral_noise_m;
  truth.turn_rad =
      c.turn_rad * e.turn_scale + (moves ? e.turn_bias_rad : 0.0) + unit(rng_) * e.turn_noise_rad;
  if (!moves) truth = {};  // standing still: no drift
  T_world_body_ = T_world_body_ * robot::step_transform(truth);
  T_odom_body_ = T_odom_body_ * robot::step_transform(c);
  executed_.push_back(truth);
  draw_sway();
  return c;
}

void SimWalker::step_up(double forward_m, double rise_m) {
  SG_EXPECTS(!stepped_up_);
  T_world_body_before_step_up_ = T_world_body_;
  // Open loop, with the same forward error model as a walking step.
  std::normal_distribution<double> unit(0.0, 1.0);
  const WalkerErrorModel& e = config_.error;
  const double forward =
      forward_m * e.forward_scale +
      unit(rng_) * (e.forward_noise_fraction * std::abs(forward_m) + e.forward_noise_floor_m);
  T_world_body_ = T_world_body_ * robot::step_transform({forward, 0, 0});
  T_world_body_.translation().z() += rise_m;
  T_odom_body_ = T_odom_body_ * robot::step_transform({forward_m, 0, 0});
  T_odom_body_.translation().z() += rise_m;
  stepped_up_ = true;
}

void SimWalker::point_head(double pan_rad, double tilt_rad) {
  const robot::HeadLimits& h = config_.head_limits;
  pan_rad_ = std::clamp(pan_rad, -h.max_pan_rad, h.max_pan_rad);
  tilt_rad_ = std::clamp(tilt_rad, h.min_tilt_rad, h.max_tilt_rad);
  draw_sway();
}

Eigen::Isometry3d SimWalker::T_body_camera() const {
  // The left camera sits camera_left_m left of the head's pan axis; the pan axis is
  // camera_forward_m ahead of the body origin. Tilt turns the camera about its own x axis.
  const Eigen::Vector3d p_body =
      Eigen::Vector3d(config_.camera_forward_m, 0, config_.eye_height_m) +
      Eigen::AngleAxisd(pan_rad_, Eigen::Vector3d::UnitZ()) *
          Eigen::Vector3d(0, config_.camera_left_m, 0);
  return T_world_camera_from_angles(p_body, pan_rad_, tilt_rad_);
}

Eigen::Isometry3d SimWalker::T_world_camera_true() const {
  return T_world_body_ * T_body_camera() * T_nominal_swayed_;
}

}  // namespace stereoguide::sim
