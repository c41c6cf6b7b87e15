#pragma once
// Online calibration of the walker's systematic gait error from successive stair measurements
// (issue 6; goes beyond paper A). Used for the last, unmeasured metres of the stair approach: the
// detector cannot see the first riser from right above it (docs/navigation.md), so the final
// ≈ 0.2 m are walked on odometry, and a 6 % step-length error would cost 1.2 cm there.
//
// Model (sim/walker.hpp): true forward progress = forward_scale · commanded, true turn of a moving
// step = commanded + turn_bias. Every fresh measurement k of the still stair (body frame) within
// max_range_m gives its line distance d_k = mid · n (from the body origin to the baseline line,
// along its normal — invariant to a rotation of the body about its origin, so turn errors do not
// leak into it) and the normal's yaw ψ_k. With X_k the commanded progress toward the line since
// the first such measurement (the anchor: its pose pushed through the composed commanded steps)
// and M_k the number of moving steps since it,
//   d_k = c − forward_scale · X_k,     ψ̂_k − ψ_k = c' + turn_bias · M_k
// (ψ̂_k: the anchor's normal yaw through the commanded steps; c, c' absorb the anchor's own error).
// Both are straight-line fits over the whole run of close measurements (a 0.9 m lever arm instead
// of one 0.1 m step), weighted by 1/σ², with Gaussian priors N(1, prior_scale_sigma²) and
// N(0, prior_turn_bias_sigma²) on the slopes. Far measurements carry range-dependent errors that
// would bias the slope, so only those within max_range_m are used; a point whose residual exceeds
// gate_sigmas (an outlier the filter's gate missed) is dropped.
#include <vector>

#include "stereoguide/navigation/stair_estimate.hpp"
#include "stereoguide/robot/walker.hpp"

namespace stereoguide::navigation {

struct GaitCalibrationConfig {
  double prior_scale_sigma = 0.05;
  double prior_turn_bias_sigma_rad = 0.01;
  double max_range_m = 1.5;
  double gate_sigmas = 4.0;
};

struct GaitEstimate {
  double forward_scale = 1.0;
  double turn_bias_rad = 0.0;
  double forward_scale_sigma = 0;  // posterior 1σ
  double turn_bias_sigma_rad = 0;
  int pairs = 0;  // measurements used after the anchor
};

class GaitCalibration {
 public:
  explicit GaitCalibration(const GaitCalibrationConfig& config = {});

  // One fresh measurement of the stair in the body frame (the raw measurement, not the fused
  // estimate), its floor range, 1σ position and yaw, and the commanded (clamped) steps since the
  // previous call. Measurements beyond max_range_m are ignored (their steps still count).
  void add(const StairBaseline& measured_body, double range_m, double sigma_m, double sigma_yaw_rad,
           const std::vector<robot::StepCommand>& commanded_since_previous);

  [[nodiscard]] GaitEstimate estimate() const;

  // The command that makes the walker execute `desired` under the estimated gait: forward divided
  // by the scale, the bias subtracted from the turn of a moving step (lateral left as it is: the
  // walker's lateral scale is a separate, unobserved parameter).
  [[nodiscard]] robot::StepCommand correct(const robot::StepCommand& desired) const;
  // The step the walker is expected to execute for `commanded` (the inverse of correct()).
  [[nodiscard]] robot::StepCommand expected_motion(const robot::StepCommand& commanded) const;

 private:
  GaitCalibrationConfig config_;
  // Weighted sums of a straight-line fit y = c + slope · u with a prior on the slope.
  struct LineFit {
    double sw = 0, su = 0, sy = 0, suu = 0, suy = 0;
    int n = 0;
    void add(double u, double y, double w);
    // slope, its 1σ, and the prediction at u (when n ≥ 2), under the prior N(prior, prior_sigma²).
    [[nodiscard]] double slope(double prior, double prior_sigma, double* slope_sigma = nullptr,
                               double* intercept = nullptr) const;
  };
  bool has_anchor_ = false;
  StairBaseline anchor_;
  Eigen::Isometry3d T_anchor_body_ = Eigen::Isometry3d::Identity();  // commanded, anchor → now
  int moving_since_anchor_ = 0;
  LineFit distance_fit_, yaw_fit_;
};

}  // namespace stereoguide::navigation
