#include "stereoguide/sim/ball_motion.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::sim {

BallMotion::BallMotion(const BallMotionOptions& o) : options_(o), rng_(o.seed) {
  SG_EXPECTS(o.radius_m > 0 && o.change_interval_s > 0 &&
             (o.max_xy.array() > o.min_xy.array()).all());
  p_ = o.start_xy;
  v_ = o.speed_mps * Eigen::Vector2d(std::cos(o.heading_rad), std::sin(o.heading_rad));
  a_rand_.setZero();
  a_.setZero();
}

Eigen::Vector3d BallMotion::center_world() const {
  return {p_.x(), p_.y(), options_.surface_z_m + options_.radius_m};
}

void BallMotion::step(double dt_s) {
  SG_EXPECTS(dt_s >= 0);
  std::normal_distribution<double> n01(0.0, 1.0);
  double left = dt_s;
  while (left > 1e-12) {
    const double h = std::min(left, 1e-3);
    if (t_s_ >= next_change_s_) {
      a_rand_ = options_.accel_sigma_mps2 * Eigen::Vector2d(n01(rng_), n01(rng_));
      next_change_s_ += options_.change_interval_s;
    }
    const double speed = v_.norm();
    const Eigen::Vector2d dir = speed > 1e-9 ? Eigen::Vector2d(v_ / speed) : Eigen::Vector2d(1, 0);
    a_ = a_rand_ + options_.speed_gain_per_s * (options_.speed_mps - speed) * dir;
    v_ += h * a_;
    p_ += h * v_;
    for (int k = 0; k < 2; ++k) {  // elastic bounce at the region's edges
      if (p_(k) < options_.min_xy(k)) {
        p_(k) = 2 * options_.min_xy(k) - p_(k);
        v_(k) = std::abs(v_(k));
      } else if (p_(k) > options_.max_xy(k)) {
        p_(k) = 2 * options_.max_xy(k) - p_(k);
        v_(k) = -std::abs(v_(k));
      }
    }
    t_s_ += h;
    left -= h;
  }
}

}  // namespace stereoguide::sim
