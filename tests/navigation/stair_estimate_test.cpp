// Step-wise fractional averaging (METHODS A6), motion compensation, gating.
#include "stereoguide/navigation/stair_estimate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "stereoguide/geometry/poses.hpp"

namespace stereoguide::navigation {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

StairBaseline stair_at(double x, double y, double yaw_rad, double width = 0.8) {
  StairBaseline s;
  s.mid_m = {x, y};
  s.normal_yaw_rad = yaw_rad;
  s.width_m = width;
  return s;
}

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle_rad(3 * std::numbers::pi / 2), -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(-3 * std::numbers::pi / 2), std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(0.3), 0.3, 1e-15);
  EXPECT_NEAR(wrap_angle_rad(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(7 * std::numbers::pi), std::numbers::pi, 1e-9);
}

TEST(BaselineFromEndpoints, NormalPointsAwayFromViewerForEitherOrder) {
  const Eigen::Vector3d a(3, 0.4, 0), b(3, -0.4, 0), eye(0, 0, 1.6);
  for (bool swap : {false, true}) {
    const StairBaseline s =
        swap ? baseline_from_endpoints(b, a, eye) : baseline_from_endpoints(a, b, eye);
    EXPECT_NEAR(s.mid_m.x(), 3, 1e-12);
    EXPECT_NEAR(s.mid_m.y(), 0, 1e-12);
    EXPECT_NEAR(s.width_m, 0.8, 1e-12);
    EXPECT_NEAR(s.normal_yaw_rad, 0, 1e-12);
  }
  // A stair seen from its side at 45°.
  const Eigen::Vector3d c(1, 0, 0), d(0, 1, 0);
  EXPECT_NEAR(baseline_from_endpoints(c, d, Eigen::Vector3d(0, 0, 0)).normal_yaw_rad, 45 * kDeg,
              1e-12);
}

TEST(BaselineInBody, CameraMeasurementMapsThroughHeadKinematics) {
  // Camera 1.6 m up, pitched 30° down, panned 10° left; the stair baseline ends are floor points.
  const Eigen::Isometry3d T_body_camera =
      T_world_camera_from_angles({0.08, 0.06, 1.6}, 10 * kDeg, 30 * kDeg);
  const Eigen::Vector3d a_body(2.5, 0.9, 0), b_body(2.9, 0.2, 0);
  StairMeasurement m;
  m.endpoint_a_left = T_body_camera.inverse() * a_body;
  m.endpoint_b_left = T_body_camera.inverse() * b_body;
  m.step_height_m = 0.1;
  const StairBaseline s = baseline_in_body(m, T_body_camera);
  EXPECT_NEAR(s.mid_m.x(), 2.7, 1e-12);
  EXPECT_NEAR(s.mid_m.y(), 0.55, 1e-12);
  const Eigen::Vector2d along = (b_body - a_body).head<2>();
  EXPECT_NEAR(s.normal().dot(along), 0, 1e-12);
  EXPECT_GT(s.normal().x(), 0);
  ASSERT_TRUE(s.step_height_m);
  // The floor plane in the camera frame: both end points lie on it, the camera is d above it.
  const FloorInCamera f = floor_in_camera(T_body_camera);
  EXPECT_NEAR(f.normal_left.dot(m.endpoint_a_left) + f.d_m, 0, 1e-12);
  EXPECT_NEAR(f.normal_left.dot(m.endpoint_b_left) + f.d_m, 0, 1e-12);
  EXPECT_NEAR(f.d_m, 1.6, 1e-12);
  EXPECT_NEAR(f.normal_left.norm(), 1, 1e-12);
}

TEST(MotionCompensation, InverseOfTheCommandedStepAndRoundTripThroughOdom) {
  const StairBaseline s_body = stair_at(2.0, 0.5, 15 * kDeg);
  const robot::StepCommand step{0.2, -0.05, 10 * kDeg};
  const StairBaseline after = compensate_motion(s_body, step);
  // Re-applying the step must return the original.
  const StairBaseline back = transform_baseline(robot::step_transform(step), after);
  EXPECT_NEAR((back.mid_m - s_body.mid_m).norm(), 0, 1e-12);
  EXPECT_NEAR(back.normal_yaw_rad, s_body.normal_yaw_rad, 1e-12);
  // A pure forward step brings the stair closer by exactly the step; a pure turn rotates it back.
  const StairBaseline f = compensate_motion(stair_at(2, 0, 0), {0.25, 0, 0});
  EXPECT_NEAR(f.mid_m.x(), 1.75, 1e-12);
  const StairBaseline t = compensate_motion(stair_at(2, 0, 0), {0, 0, 90 * kDeg});
  EXPECT_NEAR(t.mid_m.x(), 0, 1e-12);
  EXPECT_NEAR(t.mid_m.y(), -2, 1e-12);
  EXPECT_NEAR(t.normal_yaw_rad, -90 * kDeg, 1e-12);
}

TEST(FractionalAveraging, RunningMeanEqualsArithmeticMean) {
  AveragingConfig avg;
  avg.rule = FractionRule::running_mean;
  GateConfig gate;
  gate.enabled = false;
  StairFilter f(avg, gate);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0, 0.05);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double yaw_sum = 0, width_sum = 0;
  const int k = 25;
  for (int i = 0; i < k; ++i) {
    const StairBaseline m = stair_at(3 + n(rng), -0.2 + n(rng), 0.1 + n(rng), 0.8 + n(rng));
    sum += m.mid_m;
    yaw_sum += m.normal_yaw_rad;
    width_sum += m.width_m;
    f.update(m, 3, 1.6);
    EXPECT_NEAR(f.last_fraction(), 1.0 / (i + 1), 1e-15);
  }
  ASSERT_TRUE(f.estimate_odom());
  EXPECT_NEAR((f.estimate_odom()->mid_m - sum / k).norm(), 0, 1e-12);
  EXPECT_NEAR(f.estimate_odom()->normal_yaw_rad, yaw_sum / k, 1e-12);  // small angles: no wrap
  EXPECT_NEAR(f.estimate_odom()->width_m, width_sum / k, 1e-12);
}

TEST(FractionalAveraging, FixedFractionIsExponentialSmoothing) {
  AveragingConfig avg;
  avg.rule = FractionRule::fixed;
  avg.fixed_fraction = 0.3;
  GateConfig gate;
  gate.enabled = false;
  StairFilter f(avg, gate);
  // ŝ_1 = s_1; ŝ_k = ŝ_{k−1} + a (s_k − ŝ_{k−1}), computed by hand for a step input.
  f.update(stair_at(1, 0, 0), 1, 1.6);
  double expected = 1;
  for (int i = 0; i < 5; ++i) {
    f.update(stair_at(2, 0, 0), 1, 1.6);
    expected += 0.3 * (2 - expected);
    EXPECT_NEAR(f.estimate_odom()->mid_m.x(), expected, 1e-12);
  }
  EXPECT_NEAR(expected, 2 - std::pow(0.7, 5), 1e-12);
}

TEST(FractionalAveraging, YawIsAveragedOnTheCircle) {
  AveragingConfig avg;
  avg.rule = FractionRule::running_mean;
  StairFilter f(avg, GateConfig{});
  f.update(stair_at(2, 0, 179 * kDeg), 2, 1.6);
  f.update(stair_at(2, 0, -179 * kDeg), 2, 1.6);  // 2° apart across ±π, not 358°
  EXPECT_NEAR(std::abs(f.estimate_odom()->normal_yaw_rad), std::numbers::pi, 1e-9);
}

TEST(FractionalAveraging, AveragingInBodyFrameEqualsAveragingInOdom) {
  // The literal METHODS A6 form: keep ŝ in the current body frame, compensate each commanded step,
  // then average. StairFilter averages in odom; both must agree.
  AveragingConfig avg;
  avg.rule = FractionRule::fixed;
  avg.fixed_fraction = 0.4;
  GateConfig gate;
  gate.enabled = false;
  StairFilter f(avg, gate);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 0.03);
  const StairBaseline truth_odom = stair_at(4, 1, 20 * kDeg);
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();
  std::optional<StairBaseline> body_estimate;
  for (int k = 0; k < 10; ++k) {
    StairBaseline m_body = transform_baseline(T_odom_body.inverse(), truth_odom);
    m_body.mid_m += Eigen::Vector2d(n(rng), n(rng));
    m_body.normal_yaw_rad += n(rng);
    f.update(transform_baseline(T_odom_body, m_body), 3, 1.6);
    if (!body_estimate) {
      body_estimate = m_body;
    } else {
      body_estimate->mid_m += 0.4 * (m_body.mid_m - body_estimate->mid_m);
      body_estimate->normal_yaw_rad +=
          0.4 * wrap_angle_rad(m_body.normal_yaw_rad - body_estimate->normal_yaw_rad);
    }
    const robot::StepCommand step{0.2, 0.02 * (k % 3 - 1), 3 * kDeg};
    T_odom_body = T_odom_body * robot::step_transform(step);
    body_estimate = compensate_motion(*body_estimate, step);
  }
  const StairBaseline from_odom = transform_baseline(T_odom_body.inverse(), *f.estimate_odom());
  EXPECT_NEAR((from_odom.mid_m - body_estimate->mid_m).norm(), 0, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(from_odom.normal_yaw_rad - body_estimate->normal_yaw_rad), 0, 1e-12);
}

TEST(FractionalAveraging, AveragingReducesNoiseByRootK) {
  // Running mean of k independent measurements: RMS error falls as σ/√k (checked over trials).
  AveragingConfig avg;
  avg.rule = FractionRule::running_mean;
  GateConfig gate;
  gate.enabled = false;
  std::mt19937_64 rng(11);
  const double sigma = 0.04;
  std::normal_distribution<double> n(0, sigma);
  const int k = 16, trials = 400;
  double sq = 0;
  for (int t = 0; t < trials; ++t) {
    StairFilter f(avg, gate);
    for (int i = 0; i < k; ++i) f.update(stair_at(3 + n(rng), 0, 0), 3, 1.6);
    sq += std::pow(f.estimate_odom()->mid_m.x() - 3, 2);
  }
  const double rms = std::sqrt(sq / trials);
  EXPECT_NEAR(rms, sigma / std::sqrt(k), 0.15 * sigma / std::sqrt(k));
}

TEST(FractionalAveraging, VarianceWeightedTrustsThePreciseMeasurement) {
  AveragingConfig avg;  // variance_weighted by default
  StairFilter f(avg, GateConfig{});
  f.update(stair_at(3.00, 0, 0), 3, 1.6, 0.10);  // coarse
  f.update(stair_at(3.05, 0, 0), 3, 1.6, 0.01);  // precise
  // a = P/(P + R) with P = 0.1² (the first measurement's variance), R = 0.01² → a ≈ 0.990.
  EXPECT_NEAR(f.last_fraction(), 0.01 / (0.01 + 0.0001), 1e-12);
  EXPECT_NEAR(f.estimate_odom()->mid_m.x(), 3.0 + 0.05 * 0.01 / 0.0101, 1e-12);
  ASSERT_TRUE(f.sigma_position_m());
  EXPECT_LT(*f.sigma_position_m(), 0.0100);
  // Walking grows the uncertainty, so the next measurement weighs more.
  const double before = *f.sigma_position_m();
  f.predict({0.25, 0, 0}, 3);
  EXPECT_GT(*f.sigma_position_m(), before);
}

TEST(Gating, OutlierIsRejectedAndEstimateUnchanged) {
  AveragingConfig avg;
  avg.rule = FractionRule::fixed;
  StairFilter f(avg, GateConfig{});
  f.update(stair_at(3, 0, 0), 3, 1.6);
  f.update(stair_at(3.02, 0.01, 0.01), 3, 1.6);
  const StairBaseline before = *f.estimate_odom();
  EXPECT_EQ(f.update(stair_at(4.5, 0.3, 0), 3, 1.6), UpdateOutcome::gated);         // 1.5 m off
  EXPECT_EQ(f.update(stair_at(3.01, 0, 40 * kDeg), 3, 1.6), UpdateOutcome::gated);  // yaw 40° off
  EXPECT_EQ(f.gated(), 2);
  EXPECT_EQ(f.estimate_odom()->mid_m, before.mid_m);
  EXPECT_EQ(f.update(stair_at(3.03, 0, 0), 3, 1.6), UpdateOutcome::accepted);
}

TEST(Gating, PersistentDisagreementReinitialises) {
  GateConfig gate;
  gate.reset_after = 3;
  StairFilter f(AveragingConfig{}, gate);
  f.update(stair_at(3, 0, 0), 3, 1.6);  // a wrong first estimate
  EXPECT_EQ(f.update(stair_at(5, 0, 0), 5, 1.6), UpdateOutcome::gated);
  EXPECT_EQ(f.update(stair_at(5, 0, 0), 5, 1.6), UpdateOutcome::gated);
  EXPECT_EQ(f.update(stair_at(5, 0, 0), 5, 1.6), UpdateOutcome::reset);
  EXPECT_NEAR(f.estimate_odom()->mid_m.x(), 5, 1e-12);
  EXPECT_EQ(f.accepted(), 1);
}

}  // namespace
}  // namespace stereoguide::navigation
