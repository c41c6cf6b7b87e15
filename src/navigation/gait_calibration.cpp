#include "stereoguide/navigation/gait_calibration.hpp"

#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::navigation {

namespace {

// Distance from the body origin to the baseline line, along the stair normal (positive ahead).
double line_distance(const StairBaseline& s) { return s.mid_m.dot(s.normal()); }

bool moves(const robot::StepCommand& c) {
  return c.forward_m != 0 || c.lateral_m != 0 || c.turn_rad != 0;
}

}  // namespace

GaitCalibration::GaitCalibration(const GaitCalibrationConfig& config) : config_(config) {
  SG_EXPECTS(config.prior_scale_sigma > 0 && config.prior_turn_bias_sigma_rad > 0 &&
             config.max_range_m > 0);
}

void GaitCalibration::LineFit::add(double u, double y, double w) {
  sw += w;
  su += w * u;
  sy += w * y;
  suu += w * u * u;
  suy += w * u * y;
  ++n;
}

double GaitCalibration::LineFit::slope(double prior, double prior_sigma, double* slope_sigma,
                                       double* intercept) const {
  // Normal equations of  Σ w (y − c − k u)² + (k − prior)²/σ₀²  in (c, k).
  const double l = 1.0 / (prior_sigma * prior_sigma);
  if (n == 0 || sw <= 0) {
    if (slope_sigma) *slope_sigma = prior_sigma;
    if (intercept) *intercept = 0;
    return prior;
  }
  const double a11 = sw, a12 = su, a22 = suu + l;
  const double b1 = sy, b2 = suy + l * prior;
  const double det = a11 * a22 - a12 * a12;
  const double k = (a11 * b2 - a12 * b1) / det;
  if (slope_sigma) *slope_sigma = std::sqrt(a11 / det);
  if (intercept) *intercept = (b1 - a12 * k) / a11;
  return k;
}

void GaitCalibration::add(const StairBaseline& measured_body, double range_m, double sigma_m,
                          double sigma_yaw_rad,
                          const std::vector<robot::StepCommand>& commanded_since_previous) {
  SG_EXPECTS(sigma_m > 0 && sigma_yaw_rad > 0 && range_m >= 0);
  for (const robot::StepCommand& c : commanded_since_previous) {
    T_anchor_body_ = T_anchor_body_ * robot::step_transform(c);
    moving_since_anchor_ += moves(c);
  }
  if (range_m > config_.max_range_m) return;
  if (!has_anchor_) {
    has_anchor_ = true;
    anchor_ = measured_body;
    T_anchor_body_ = Eigen::Isometry3d::Identity();
    moving_since_anchor_ = 0;
  }
  const StairBaseline predicted = transform_baseline(T_anchor_body_.inverse(), anchor_);
  // Distance fit in u = −X (so the slope is +forward_scale), y = d_k.
  const double u = -(line_distance(anchor_) - line_distance(predicted));
  const double y = line_distance(measured_body);
  const double m = moving_since_anchor_;
  const double y_yaw = wrap_angle_rad(predicted.normal_yaw_rad - measured_body.normal_yaw_rad);
  const double w = 1.0 / (sigma_m * sigma_m), w_yaw = 1.0 / (sigma_yaw_rad * sigma_yaw_rad);
  if (distance_fit_.n >= 2) {
    double ks = 0, c = 0, kb = 0, cb = 0;
    const double k = distance_fit_.slope(1.0, config_.prior_scale_sigma, &ks, &c);
    const double b = yaw_fit_.slope(0.0, config_.prior_turn_bias_sigma_rad, &kb, &cb);
    const double r_pos = y - (c + k * u), r_yaw = y_yaw - (cb + b * m);
    if (std::abs(r_pos) > config_.gate_sigmas * std::hypot(sigma_m, ks * u) ||
        std::abs(r_yaw) > config_.gate_sigmas * std::hypot(sigma_yaw_rad, kb * m)) {
      return;
    }
  }
  distance_fit_.add(u, y, w);
  yaw_fit_.add(m, y_yaw, w_yaw);
}

GaitEstimate GaitCalibration::estimate() const {
  GaitEstimate e;
  e.forward_scale = distance_fit_.slope(1.0, config_.prior_scale_sigma, &e.forward_scale_sigma);
  e.turn_bias_rad = yaw_fit_.slope(0.0, config_.prior_turn_bias_sigma_rad, &e.turn_bias_sigma_rad);
  e.pairs = std::max(0, distance_fit_.n - 1);
  return e;
}

robot::StepCommand GaitCalibration::correct(const robot::StepCommand& desired) const {
  const GaitEstimate e = estimate();
  robot::StepCommand c = desired;
  c.forward_m = desired.forward_m / e.forward_scale;
  if (moves(desired)) c.turn_rad = desired.turn_rad - e.turn_bias_rad;
  return c;
}

robot::StepCommand GaitCalibration::expected_motion(const robot::StepCommand& commanded) const {
  const GaitEstimate e = estimate();
  robot::StepCommand t = commanded;
  t.forward_m = commanded.forward_m * e.forward_scale;
  if (moves(commanded)) t.turn_rad = commanded.turn_rad + e.turn_bias_rad;
  return t;
}

}  // namespace stereoguide::navigation
