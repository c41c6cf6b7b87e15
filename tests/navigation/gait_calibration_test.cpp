// Online gait calibration (navigation/gait_calibration.hpp): the forward scale and turn bias of a
// drifting walker learnt from stair measurements, its prior, the outlier gate, and the command
// correction round trip.
#include "stereoguide/navigation/gait_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace stereoguide::navigation {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// A walker that walks toward a stair 1.2 m ahead with a known gait error; after every step the
// stair is "measured" in the body frame (truth + optional Gaussian noise on the midpoint and yaw).
struct Walk {
  double scale = 1.05, bias_rad = 0.4 * kDeg;
  double sigma_m = 0.0, sigma_yaw_rad = 0.0;
  int outlier_at = -1;  // measurement index shifted by 0.2 m
  std::uint64_t seed = 1;

  GaitEstimate run(GaitCalibration& g) const {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    StairBaseline stair_world;
    stair_world.mid_m = {1.2, 0.05};
    stair_world.normal_yaw_rad = 2 * kDeg;
    stair_world.width_m = 0.8;
    std::vector<robot::StepCommand> since;
    for (int k = 0; k < 9; ++k) {
      StairBaseline m = transform_baseline(T_world_body.inverse(), stair_world);
      m.mid_m += Eigen::Vector2d(n(rng), n(rng)) * sigma_m;
      m.normal_yaw_rad += n(rng) * sigma_yaw_rad;
      if (k == outlier_at) m.mid_m.x() += 0.2;
      g.add(m, m.mid_m.norm(), std::max(sigma_m, 1e-4), std::max(sigma_yaw_rad, 1e-5), since);
      since.clear();
      const robot::StepCommand c{0.1, 0.0, 0.0};
      const robot::StepCommand truth{c.forward_m * scale, c.lateral_m, c.turn_rad + bias_rad};
      T_world_body = T_world_body * robot::step_transform(truth);
      since.push_back(c);
    }
    return g.estimate();
  }
};

TEST(GaitCalibration, WithoutMeasurementsTheEstimateIsThePrior) {
  GaitCalibration g;
  const GaitEstimate e = g.estimate();
  EXPECT_EQ(e.forward_scale, 1.0);
  EXPECT_EQ(e.turn_bias_rad, 0.0);
  EXPECT_EQ(e.pairs, 0);
  EXPECT_DOUBLE_EQ(e.forward_scale_sigma, GaitCalibrationConfig{}.prior_scale_sigma);
}

TEST(GaitCalibration, RecoversScaleAndTurnBiasFromExactMeasurements) {
  GaitCalibration g;
  const GaitEstimate e = Walk{}.run(g);
  EXPECT_EQ(e.pairs, 8);
  // The model ignores that the biased turns swing the heading against the stair normal (progress ∝
  // cos of a few degrees): 5e-4 of the scale; the prior's pull is negligible with exact data.
  EXPECT_NEAR(e.forward_scale, 1.05, 1e-3);
  EXPECT_NEAR(e.turn_bias_rad, 0.4 * kDeg, 1e-4 * kDeg);
}

TEST(GaitCalibration, NoisyMeasurementsGiveTheScaleWithinItsStatedSigma) {
  // Head-sway-sized noise (7 mm, 0.3°): the estimate is within 4σ of the truth in every run, and
  // much closer to it than the prior (scale 1) on average.
  double mean_abs_err = 0;
  for (int run = 0; run < 20; ++run) {
    Walk w;
    w.sigma_m = 0.007;
    w.sigma_yaw_rad = 0.3 * kDeg;
    w.seed = 100 + run;
    GaitCalibration g;
    const GaitEstimate e = w.run(g);
    EXPECT_LT(std::abs(e.forward_scale - 1.05), 4 * e.forward_scale_sigma) << "run " << run;
    EXPECT_LT(std::abs(e.turn_bias_rad - 0.4 * kDeg), 4 * e.turn_bias_sigma_rad) << "run " << run;
    mean_abs_err += std::abs(e.forward_scale - 1.05) / 20;
  }
  EXPECT_LT(mean_abs_err, 0.02);
}

TEST(GaitCalibration, AnOutlierIsGated) {
  Walk w;
  w.sigma_m = 0.002;
  w.outlier_at = 6;
  GaitCalibration g;
  const GaitEstimate e = w.run(g);
  EXPECT_EQ(e.pairs, 7);  // 8 pairs, one dropped
  EXPECT_NEAR(e.forward_scale, 1.05, 0.02);
}

TEST(GaitCalibration, FarMeasurementsAreNotUsed) {
  GaitCalibrationConfig c;
  c.max_range_m = 0.5;  // only the last few measurements of the walk are this close
  GaitCalibration g(c);
  const GaitEstimate e = Walk{}.run(g);
  EXPECT_LT(e.pairs, 8);
  EXPECT_GT(e.pairs, 0);
}

TEST(GaitCalibration, CorrectIsTheInverseOfTheExpectedMotion) {
  GaitCalibration g;
  Walk{}.run(g);
  const robot::StepCommand want{0.08, 0.02, 0.01};
  const robot::StepCommand cmd = g.correct(want);
  const robot::StepCommand got = g.expected_motion(cmd);
  EXPECT_NEAR(got.forward_m, want.forward_m, 1e-12);
  EXPECT_NEAR(got.lateral_m, want.lateral_m, 1e-12);
  EXPECT_NEAR(got.turn_rad, want.turn_rad, 1e-12);
  EXPECT_LT(cmd.forward_m, want.forward_m);  // steps come out long: command shorter ones
  // Standing still stays standing still (the walker adds no bias to a zero step).
  const robot::StepCommand none = g.correct({});
  EXPECT_EQ(none.turn_rad, 0.0);
}

}  // namespace
}  // namespace stereoguide::navigation
