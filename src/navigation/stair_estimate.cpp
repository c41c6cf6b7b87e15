#include "stereoguide/navigation/stair_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::navigation {

const char* filter_name(FractionRule rule) {
  switch (rule) {
    case FractionRule::fixed:
      return "paper";
    case FractionRule::running_mean:
      return "mean";
    case FractionRule::variance_weighted:
      return "variance";
  }
  return "?";
}

std::optional<FractionRule> fraction_rule_from_filter_name(const std::string& name) {
  for (const FractionRule r :
       {FractionRule::fixed, FractionRule::running_mean, FractionRule::variance_weighted})
    if (name == filter_name(r)) return r;
  return std::nullopt;
}

double wrap_angle_rad(double angle_rad) {
  const double two_pi = 2 * kPi;
  double a = std::fmod(angle_rad + kPi, two_pi);
  if (a < 0) a += two_pi;
  return a - kPi == -kPi ? kPi : a - kPi;
}

StairBaseline baseline_from_endpoints(const Eigen::Vector3d& a_F, const Eigen::Vector3d& b_F,
                                      const Eigen::Vector3d& viewpoint_F) {
  const Eigen::Vector2d a = a_F.head<2>(), b = b_F.head<2>();
  const Eigen::Vector2d along = b - a;
  SG_EXPECTS(along.norm() > 1e-9);
  StairBaseline s;
  s.mid_m = 0.5 * (a + b);
  s.width_m = along.norm();
  Eigen::Vector2d n(-along.y(), along.x());  // perpendicular
  n.normalize();
  if (n.dot(s.mid_m - viewpoint_F.head<2>()) < 0) n = -n;  // away from the viewer: up the stair
  s.normal_yaw_rad = std::atan2(n.y(), n.x());
  return s;
}

StairBaseline baseline_in_body(const StairMeasurement& m, const Eigen::Isometry3d& T_body_camera) {
  StairBaseline s =
      baseline_from_endpoints(T_body_camera * m.endpoint_a_left, T_body_camera * m.endpoint_b_left,
                              T_body_camera.translation());
  s.step_height_m = m.step_height_m;
  return s;
}

StairBaseline transform_baseline(const Eigen::Isometry3d& T_A_B, const StairBaseline& s_B) {
  const Eigen::Vector3d x_axis = T_A_B.linear().col(0);
  const double yaw = std::atan2(x_axis.y(), x_axis.x());
  const Eigen::Rotation2Dd R(yaw);
  StairBaseline s_A = s_B;
  s_A.mid_m = R * s_B.mid_m + T_A_B.translation().head<2>();
  s_A.normal_yaw_rad = wrap_angle_rad(s_B.normal_yaw_rad + yaw);
  return s_A;
}

StairBaseline compensate_motion(const StairBaseline& s_body_prev,
                                const robot::StepCommand& commanded) {
  return transform_baseline(robot::step_transform(commanded).inverse(), s_body_prev);
}

FloorInCamera floor_in_camera(const Eigen::Isometry3d& T_body_camera) {
  // Floor z_body = 0: e_zᵀ (R p_cam + t) = 0  ⇒  n_left = Rᵀ e_z (up), d = t_z (camera height).
  return {T_body_camera.linear().transpose() * Eigen::Vector3d::UnitZ(),
          T_body_camera.translation().z()};
}

void StairFilter::predict(const robot::StepCommand& commanded, double range_m) {
  const AveragingConfig& c = averaging_;
  const double moved_m = std::hypot(commanded.forward_m, commanded.lateral_m);
  const bool moves = moved_m > 0 || commanded.turn_rad != 0;
  if (!moves || !estimate_) return;
  // The stair's position in odom, as a new measurement will see it, drifts with the odometry
  // error of this step: a translation error ∝ step length, and a heading error that swings the
  // stair about the robot by (heading error · range).
  const double s_translation = c.odometry_sigma_per_m * moved_m + c.odometry_sigma_floor_m;
  const double s_swing = c.odometry_yaw_sigma_rad * range_m;
  var_position_m2_ += s_translation * s_translation + s_swing * s_swing;
  var_yaw_rad2_ += c.odometry_yaw_sigma_rad * c.odometry_yaw_sigma_rad;
}

void StairFilter::apply_drift(const Eigen::Isometry3d& T_odom_drift) {
  if (estimate_) estimate_ = transform_baseline(T_odom_drift, *estimate_);
}

std::optional<double> StairFilter::sigma_position_m() const {
  if (!estimate_ || averaging_.rule != FractionRule::variance_weighted) return std::nullopt;
  return std::sqrt(var_position_m2_);
}

UpdateOutcome StairFilter::update(const StairBaseline& measured_odom, double range_m,
                                  double camera_height_m, std::optional<double> sigma_position_m) {
  SG_EXPECTS(camera_height_m > 0 && range_m >= 0);
  const AveragingConfig& c = averaging_;
  const double h = camera_height_m;
  const double sigma_meas = sigma_position_m.value_or(
      c.sigma_angle_rad * (h * h + range_m * range_m) / h + c.sigma_floor_m);
  const double var_meas = sigma_meas * sigma_meas;
  const double var_meas_yaw = c.sigma_yaw_rad * c.sigma_yaw_rad;

  auto initialise = [&](UpdateOutcome outcome) {
    estimate_ = measured_odom;
    var_position_m2_ = var_meas;
    var_yaw_rad2_ = var_meas_yaw;
    accepted_ = 1;
    consecutive_gated_ = 0;
    last_fraction_ = 1;
    return outcome;
  };
  if (!estimate_) return initialise(UpdateOutcome::initialized);

  // Gate on the innovation (METHODS A6 assumes measurements of one stair; an outlier would pull the
  // average by a_k of its error).
  const double innovation_m = (measured_odom.mid_m - estimate_->mid_m).norm();
  const double innovation_yaw =
      wrap_angle_rad(measured_odom.normal_yaw_rad - estimate_->normal_yaw_rad);
  if (gate_.enabled) {
    const double sigma_pred = c.rule == FractionRule::variance_weighted
                                  ? std::sqrt(var_position_m2_ + var_meas)
                                  : sigma_meas;
    const double gate_m =
        std::max(gate_.gate_min_m, gate_.gate_relative * range_m) + gate_.gate_sigmas * sigma_pred;
    if (innovation_m > gate_m || std::abs(innovation_yaw) > gate_.gate_yaw_rad) {
      ++gated_total_;
      if (++consecutive_gated_ >= gate_.reset_after) return initialise(UpdateOutcome::reset);
      return UpdateOutcome::gated;
    }
  }
  consecutive_gated_ = 0;
  ++accepted_;

  double a = 1, a_yaw = 1;
  switch (c.rule) {
    case FractionRule::running_mean:
      a = a_yaw = 1.0 / accepted_;
      break;
    case FractionRule::fixed:
      SG_EXPECTS(c.fixed_fraction > 0 && c.fixed_fraction <= 1);
      a = a_yaw = c.fixed_fraction;
      break;
    case FractionRule::variance_weighted:
      a = var_position_m2_ / (var_position_m2_ + var_meas);
      a_yaw = var_yaw_rad2_ / (var_yaw_rad2_ + var_meas_yaw);
      var_position_m2_ = (1 - a) * var_position_m2_;
      var_yaw_rad2_ = (1 - a_yaw) * var_yaw_rad2_;
      break;
  }
  // ŝ_k = ŝ_{k−1} + a_k (s_k − ŝ_{k−1})   (METHODS A6)
  StairBaseline& s = *estimate_;
  s.mid_m += a * (measured_odom.mid_m - s.mid_m);
  s.normal_yaw_rad = wrap_angle_rad(s.normal_yaw_rad + a_yaw * innovation_yaw);
  s.width_m += a * (measured_odom.width_m - s.width_m);
  if (measured_odom.step_height_m) {
    s.step_height_m = s.step_height_m
                          ? *s.step_height_m + a * (*measured_odom.step_height_m - *s.step_height_m)
                          : *measured_odom.step_height_m;
  }
  last_fraction_ = a;
  return UpdateOutcome::accepted;
}

}  // namespace stereoguide::navigation
