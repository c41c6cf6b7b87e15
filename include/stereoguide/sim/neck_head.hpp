#pragma once
// Simulated pan/tilt neck carrying a stereo pair (robot::PanTiltHead): two joints with position,
// rate and acceleration limits, integrated in sub-steps of ≤ 1 ms. Base frame = the simulator's
// world frame here (x forward, y left, z up; docs/conventions.md).
//
// Kinematics (also the robot's belief: the simulated neck has no kinematic error):
//   T_base_left(pan, tilt) = Trans(neck_base_m) · R_z(pan) · R_y(−tilt) ·
//   Trans(left_camera_offset_m) · R_fwd
// with R_fwd = R_world_camera_forward() (camera z along the neck's x, image x to −y, image y to
// −z), tilt positive up (a rotation about +y by −tilt lifts the x axis). The right camera follows
// from the rig: T_base_right = T_base_left · T_left_right.
#include <Eigen/Geometry>

#include "stereoguide/robot/pan_tilt_head.hpp"

namespace stereoguide::sim {

struct NeckHeadConfig {
  robot::PanTiltHeadLimits limits{};
  Eigen::Vector3d neck_base_m{0.0, 0.0, 1.25};
  // Left camera centre in the neck's rotated frame (x forward, y left, z up): ahead of the tilt
  // axis and half a baseline to the left.
  Eigen::Vector3d left_camera_offset_m{0.06, 0.05, 0.08};
  robot::PanTilt start{};
};

class NeckHead final : public robot::PanTiltHead {
 public:
  explicit NeckHead(const NeckHeadConfig& config);

  void command_rate(const robot::PanTiltRate& rate) override;
  void command_target(const robot::PanTilt& target) override;
  robot::PanTilt joint_angles() const override { return q_; }
  robot::PanTiltHeadLimits limits() const override { return config_.limits; }
  Eigen::Isometry3d T_base_left(const robot::PanTilt& joints) const override;
  void advance(double dt_s) override;

  // Simulator only: joint velocities now.
  robot::PanTiltRate joint_rates() const { return {qd_pan_, qd_tilt_}; }
  const NeckHeadConfig& config() const { return config_; }

 private:
  enum class Mode { rate, target };
  NeckHeadConfig config_;
  robot::PanTilt q_;
  double qd_pan_ = 0, qd_tilt_ = 0;
  Mode mode_ = Mode::rate;
  robot::PanTiltRate rate_cmd_{};
  robot::PanTilt target_{};
};

}  // namespace stereoguide::sim
