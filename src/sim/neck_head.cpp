#include "stereoguide/sim/neck_head.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/poses.hpp"

namespace stereoguide::sim {
namespace {

// One joint over h seconds: accelerate (≤ a_max) toward the desired rate, integrate, stop at the
// position limits.
void step_joint(double& q, double& qd, double qd_des, double h, double q_min, double q_max,
                double a_max) {
  const double dv = std::clamp(qd_des - qd, -a_max * h, a_max * h);
  qd += dv;
  q += qd * h;
  if (q < q_min) {
    q = q_min;
    qd = std::max(0.0, qd);
  } else if (q > q_max) {
    q = q_max;
    qd = std::min(0.0, qd);
  }
}

// Rate that still stops at the target under the acceleration limit: sign(e) · min(v_max, √(2 a
// |e|)).
double rate_toward(double error, double v_max, double a_max) {
  return std::copysign(std::min(v_max, std::sqrt(2 * a_max * std::abs(error))), error);
}

}  // namespace

NeckHead::NeckHead(const NeckHeadConfig& config)
    : config_(config), q_(config.limits.clamp(config.start)) {
  const auto& l = config.limits;
  SG_EXPECTS(l.max_rate_radps > 0 && l.max_accel_radps2 > 0 && l.min_pan_rad < l.max_pan_rad &&
             l.min_tilt_rad < l.max_tilt_rad);
  target_ = q_;
}

void NeckHead::command_rate(const robot::PanTiltRate& rate) {
  const double v = config_.limits.max_rate_radps;
  mode_ = Mode::rate;
  rate_cmd_ = {std::clamp(rate.pan_radps, -v, v), std::clamp(rate.tilt_radps, -v, v)};
}

void NeckHead::command_target(const robot::PanTilt& target) {
  mode_ = Mode::target;
  target_ = config_.limits.clamp(target);
}

Eigen::Isometry3d NeckHead::T_base_left(const robot::PanTilt& j) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = config_.neck_base_m;
  T.linear() = (Eigen::AngleAxisd(j.pan_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-j.tilt_rad, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  Eigen::Isometry3d T_neck_left = Eigen::Isometry3d::Identity();
  T_neck_left.translation() = config_.left_camera_offset_m;
  T_neck_left.linear() = R_world_camera_forward();
  return T * T_neck_left;
}

void NeckHead::advance(double dt_s) {
  SG_EXPECTS(dt_s >= 0);
  const auto& l = config_.limits;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / 1e-3)));
  const double h = dt_s / n;
  for (int i = 0; i < n && h > 0; ++i) {
    double pan_des = rate_cmd_.pan_radps, tilt_des = rate_cmd_.tilt_radps;
    if (mode_ == Mode::target) {
      pan_des = rate_toward(target_.pan_rad - q_.pan_rad, l.max_rate_radps, l.max_accel_radps2);
      tilt_des = rate_toward(target_.tilt_rad - q_.tilt_rad, l.max_rate_radps, l.max_accel_radps2);
    }
    step_joint(q_.pan_rad, qd_pan_, pan_des, h, l.min_pan_rad, l.max_pan_rad, l.max_accel_radps2);
    step_joint(q_.tilt_rad, qd_tilt_, tilt_des, h, l.min_tilt_rad, l.max_tilt_rad,
               l.max_accel_radps2);
  }
}

}  // namespace stereoguide::sim
