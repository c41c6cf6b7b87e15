// Closed-loop stair approach against the simulated walker with synthetic noisy measurements
// (issue 6): success rates, strategies compared, fault handling. Truth comes from sim::SimWalker.
#include "stereoguide/navigation/stair_approach.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "navigation/synthetic_sensor.hpp"
#include "stereoguide/sim/walker.hpp"

namespace stereoguide::navigation {
namespace {

using testing::approach_truth;
using testing::SyntheticSensorOptions;
using testing::SyntheticStairSensor;
using testing::SyntheticStairTruth;

constexpr double kDeg = std::numbers::pi / 180;

sim::SimWalkerConfig walker_at(double distance_m, double bearing_rad, double yaw_offset_rad,
                               std::uint64_t seed) {
  // Stair at the world origin facing +x (the robot approaches from −x).
  sim::SimWalkerConfig c;
  const Eigen::Vector2d p =
      -distance_m * Eigen::Vector2d(std::cos(bearing_rad), std::sin(bearing_rad));
  const double yaw = std::atan2(-p.y(), -p.x()) + yaw_offset_rad;
  c.T_world_body_start = Eigen::Isometry3d::Identity();
  c.T_world_body_start.translation() = Eigen::Vector3d(p.x(), p.y(), 0);
  c.T_world_body_start.linear() =
      Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.seed = seed;
  return c;
}

struct Outcome {
  StairApproachResult result;
  testing::ApproachTruth truth;
  bool success = false;
};

Outcome run(const sim::SimWalkerConfig& wc, const StairApproachConfig& cc,
            const SyntheticSensorOptions& so) {
  sim::SimWalker walker(wc);
  SyntheticStairTruth truth;
  SyntheticStairSensor sensor(walker, truth, so);
  Outcome o;
  o.result = approach_stair(
      walker, [&](const FloorInCamera& f) { return sensor(f); }, cc);
  o.truth = approach_truth(walker, truth, cc.target_clearance_m);
  o.success = o.result.status == ApproachStatus::stepped_up &&
              std::abs(o.truth.clearance_error_m) <= 0.015 &&
              std::abs(o.truth.yaw_error_rad) <= 2 * kDeg;
  return o;
}

TEST(PlanStep, PerfectWalkerAndSensorArriveOnTheGoal) {
  sim::SimWalkerConfig wc = walker_at(3.0, 10 * kDeg, 20 * kDeg, 1);
  wc.error = {1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // exact steps
  wc.sway = {0.0, 0.0};
  SyntheticSensorOptions so;
  so.ray_sigma_rad = 0;
  StairApproachConfig cc;
  const Outcome o = run(wc, cc, so);
  ASSERT_EQ(o.result.status, ApproachStatus::stepped_up) << o.result.detail;
  EXPECT_LT(std::abs(o.truth.clearance_error_m), cc.arrive_forward_m);
  EXPECT_LT(std::abs(o.truth.yaw_error_rad), cc.arrive_yaw_rad);
  EXPECT_LT(std::abs(o.truth.lateral_offset_m), cc.arrive_lateral_m);
  EXPECT_LE(o.result.steps, 40);
}

TEST(PlanStep, LastStepsAreShortenedToLandOnTheGoal) {
  StairBaseline s;
  s.mid_m = {0.75, 0};
  s.width_m = 0.8;
  robot::WalkerGeometry g;
  StairApproachConfig cc;
  robot::StepLimits lim;
  // Goal 0.75 − 0.05 − 0.12 = 0.58 m ahead: final approach, steps ≤ 0.10 → 6 equal steps of 0.0967.
  const auto step = plan_step(s, lim, g, cc);
  ASSERT_TRUE(step);
  EXPECT_NEAR(step->forward_m, 0.58 / 6, 1e-12);
  EXPECT_NEAR(step->lateral_m, 0, 1e-12);
  // Further away: full-length equal steps.
  s.mid_m = {0.97, 0};  // goal 0.80 ahead → 4 steps of 0.2
  EXPECT_NEAR(plan_step(s, lim, g, cc)->forward_m, 0.2, 1e-12);
  // On the goal: nothing to do.
  s.mid_m = {0.17 + 0.001, 0.005};
  EXPECT_FALSE(plan_step(s, lim, g, cc));
  // Far away and to the side: turn toward the goal first (clamped to the turn limit).
  s.mid_m = {0.5, 3.0};
  const auto turn = plan_step(s, lim, g, cc);
  ASSERT_TRUE(turn);
  EXPECT_NEAR(turn->turn_rad, lim.max_turn_rad, 1e-12);
  EXPECT_EQ(turn->forward_m, 0);
}

TEST(StairApproach, StagedSucceedsWithNoisyWalkingAndOpenLoopIsWorse) {
  // Random starts 2–6 m, ±30° yaw, drifting walker, swaying head (defaults of sim::SimWalker).
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> dist(2, 6), bearing(-20 * kDeg, 20 * kDeg),
      yaw(-30 * kDeg, 30 * kDeg), scale(0.94, 1.06), bias(-0.6 * kDeg, 0.6 * kDeg);
  const int trials = 30;
  int staged_ok = 0, open_ok = 0;
  std::vector<double> staged_err, open_err;
  for (int t = 0; t < trials; ++t) {
    sim::SimWalkerConfig wc = walker_at(dist(rng), bearing(rng), yaw(rng), 100 + t);
    wc.error.forward_scale = scale(rng);
    wc.error.turn_bias_rad = bias(rng);
    SyntheticSensorOptions so;
    so.seed = 500 + t;
    StairApproachConfig cc;
    const Outcome staged = run(wc, cc, so);
    cc.strategy = MeasurementStrategy::open_loop;
    const Outcome open = run(wc, cc, so);
    staged_ok += staged.success;
    open_ok += open.success;
    staged_err.push_back(std::abs(staged.truth.clearance_error_m));
    open_err.push_back(std::abs(open.truth.clearance_error_m));
    EXPECT_EQ(staged.result.status, ApproachStatus::stepped_up) << staged.result.detail;
  }
  std::sort(staged_err.begin(), staged_err.end());
  std::sort(open_err.begin(), open_err.end());
  EXPECT_GE(staged_ok, 28) << "staged success " << staged_ok << "/" << trials;
  EXPECT_LT(staged_err[trials * 95 / 100], 0.015);
  EXPECT_GT(open_err[trials / 2], 3 * staged_err[trials / 2])
      << "open-loop median " << open_err[trials / 2];
  EXPECT_LT(open_ok, staged_ok);
}

TEST(StairApproach, EveryStepMeasuresMoreThanStaged) {
  sim::SimWalkerConfig wc = walker_at(5.0, 5 * kDeg, -15 * kDeg, 9);
  SyntheticSensorOptions so;
  StairApproachConfig cc;
  const Outcome staged = run(wc, cc, so);
  cc.strategy = MeasurementStrategy::every_step;
  const Outcome every = run(wc, cc, so);
  cc.strategy = MeasurementStrategy::open_loop;
  const Outcome open = run(wc, cc, so);
  EXPECT_TRUE(staged.success && every.success);
  EXPECT_GT(every.result.measurements, staged.result.measurements);
  EXPECT_EQ(open.result.measurements, 1);
}

TEST(StairApproachFaults, StairNeverFoundStopsWithoutStepping) {
  sim::SimWalkerConfig wc = walker_at(3.0, 0, 0, 2);
  SyntheticSensorOptions so;
  so.blind_after_calls = 0;
  const Outcome o = run(wc, StairApproachConfig{}, so);
  EXPECT_EQ(o.result.status, ApproachStatus::stair_not_found);
  EXPECT_EQ(o.result.steps, 0);
  EXPECT_FALSE(o.success);
  EXPECT_FALSE(o.result.detail.empty());
  const StairApproachConfig defaults;
  EXPECT_EQ(o.result.sensor_calls,
            static_cast<int>(defaults.scan_pan_rad.size() * defaults.scan_tilt_rad.size() *
                             defaults.scan_looks));
}

TEST(StairApproachFaults, StairOutsideTheInitialViewIsFoundByScanning) {
  // Robot turned 55° away from the stair: not in view with the head straight.
  sim::SimWalkerConfig wc = walker_at(3.0, 0, 55 * kDeg, 3);
  const Outcome o = run(wc, StairApproachConfig{}, SyntheticSensorOptions{});
  EXPECT_GT(o.result.sensor_calls, o.result.measurements);  // the straight-ahead look missed
  EXPECT_TRUE(o.success) << to_string(o.result.status) << " clearance error "
                         << o.truth.clearance_error_m;
}

TEST(StairApproachFaults, LostStairStopsTheRobotAndNeverClaimsSuccess) {
  sim::SimWalkerConfig wc = walker_at(4.0, 0, 10 * kDeg, 4);
  SyntheticSensorOptions so;
  so.blind_after_calls = 3;  // the stair vanishes from view during the approach
  StairApproachConfig cc;
  sim::SimWalker walker(wc);
  SyntheticStairSensor sensor(walker, SyntheticStairTruth{}, so);
  const StairApproachResult r = approach_stair(
      walker, [&](const FloorInCamera& f) { return sensor(f); }, cc);
  EXPECT_EQ(r.status, ApproachStatus::stair_lost);
  EXPECT_FALSE(walker.stepped_up());
  EXPECT_GT(r.reacquisitions, 0);
  // It stopped where it lost the stair: no step after the last successful measurement's stage.
  EXPECT_LE(r.steps, 3 * cc.stage_steps);
  EXPECT_EQ(walker.steps_taken(), r.steps);
}

TEST(StairApproachFaults, OutliersAreGatedAndTheApproachStillSucceeds) {
  int ok = 0, gated = 0;
  const int trials = 6;
  for (int t = 0; t < trials; ++t) {
    sim::SimWalkerConfig wc = walker_at(4.0, 5 * kDeg, -10 * kDeg, 40 + t);
    SyntheticSensorOptions so;
    so.outlier_probability = 0.2;
    so.seed = 77 + t;
    StairApproachConfig cc;
    cc.strategy = MeasurementStrategy::every_step;
    const Outcome o = run(wc, cc, so);
    ok += o.success;
    gated += o.result.gated;
  }
  EXPECT_GT(gated, 0);
  EXPECT_GE(ok, trials - 1);
}

TEST(StairApproachFaults, WithoutGatingOutliersDoHarm) {
  // The same outlier stream with the gate off: the fixed-fraction average absorbs the outliers.
  sim::SimWalkerConfig wc = walker_at(4.0, 5 * kDeg, -10 * kDeg, 40);
  SyntheticSensorOptions so;
  so.outlier_probability = 0.3;
  so.seed = 77;
  StairApproachConfig cc;
  cc.strategy = MeasurementStrategy::every_step;
  cc.averaging.rule = FractionRule::fixed;
  cc.gating.enabled = false;
  const Outcome ungated = run(wc, cc, so);
  cc.gating.enabled = true;
  const Outcome gated = run(wc, cc, so);
  EXPECT_GT(gated.result.gated, 0);
  EXPECT_LT(std::abs(gated.truth.clearance_error_m), std::abs(ungated.truth.clearance_error_m));
}

TEST(StairApproachFaults, TheStairBrieflyOutOfViewIsReacquiredByStoppingAndLookingAgain) {
  sim::SimWalkerConfig wc = walker_at(4.0, 5 * kDeg, 10 * kDeg, 6);
  SyntheticSensorOptions so;
  so.hidden_from_call = 4;  // two looks during the approach see nothing
  so.hidden_calls = 2;
  StairApproachConfig cc;
  const Outcome o = run(wc, cc, so);
  EXPECT_GT(o.result.reacquisitions, 0);
  EXPECT_EQ(o.result.sensor_calls, o.result.measurements + 2);
  EXPECT_TRUE(o.success) << to_string(o.result.status) << " " << o.result.detail;
}

TEST(StairApproach, NeverMeasuresCloserThanTheDetectorCanAndFinishesBlindAndAccurately) {
  // The sensor, like the rendered detector, sees nothing closer than 0.2 m; the controller takes
  // its last look at 0.25 m and walks the last ≈ 0.16 m on gait-corrected odometry.
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> dist(2, 6), yaw(-30 * kDeg, 30 * kDeg), scale(0.94, 1.06);
  const StairApproachConfig cc;
  int ok = 0;
  const int trials = 12;
  for (int t = 0; t < trials; ++t) {
    sim::SimWalkerConfig wc = walker_at(dist(rng), 0.0, yaw(rng), 300 + t);
    wc.error.forward_scale = scale(rng);
    SyntheticSensorOptions so;
    so.min_distance_m = 0.20;
    so.seed = 900 + t;
    sim::SimWalker walker(wc);
    SyntheticStairTruth truth;
    SyntheticStairSensor sensor(walker, truth, so);
    const StairApproachResult r = approach_stair(
        walker, [&](const FloorInCamera& f) { return sensor(f); }, cc);
    const testing::ApproachTruth at = approach_truth(walker, truth, cc.target_clearance_m);
    ASSERT_EQ(r.status, ApproachStatus::stepped_up) << r.detail;
    // No look from inside the detector's blind zone (last look within its tolerance + sway).
    EXPECT_GE(sensor.closest_m(), cc.min_measure_distance_m - cc.last_look_tolerance_m - 0.01);
    EXPECT_GT(r.blind_steps, 0);
    EXPECT_NEAR(r.blind_distance_m, 0.16, 0.03);
    ASSERT_TRUE(r.last_look_body);
    ok += std::abs(at.clearance_error_m) <= 0.015 && std::abs(at.yaw_error_rad) <= 2 * kDeg;
  }
  EXPECT_GE(ok, trials - 1);
}

TEST(StairApproach, GaitCalibrationMakesTheBlindFinishAccurateWithALongStride) {
  // Steps 6 % long: without the learnt correction the blind 0.16 m overshoots by ≈ 1 cm on top of
  // the lagging estimate; with it the mean error is much smaller.
  double with = 0, without = 0;
  const int trials = 8;
  for (int t = 0; t < trials; ++t) {
    sim::SimWalkerConfig wc = walker_at(3.0 + 0.3 * t, 0.0, 10 * kDeg, 500 + t);
    wc.error.forward_scale = 1.06;
    SyntheticSensorOptions so;
    so.seed = 40 + t;
    StairApproachConfig cc;
    with += std::abs(run(wc, cc, so).truth.clearance_error_m) / trials;
    cc.calibrate_gait = false;
    without += std::abs(run(wc, cc, so).truth.clearance_error_m) / trials;
  }
  EXPECT_LT(with, 0.6 * without) << "with " << with << " without " << without;
  EXPECT_LT(with, 0.008);
}

TEST(MeasurementSigma, CombinesTheDetectorAndTheHeadKinematics) {
  const AveragingConfig a;
  const double kin = measurement_sigma_m(a, 1.6, 2.0, std::nullopt);
  EXPECT_NEAR(kin, a.sigma_angle_rad * (1.6 * 1.6 + 4.0) / 1.6 + a.sigma_floor_m, 1e-15);
  EXPECT_NEAR(measurement_sigma_m(a, 1.6, 2.0, 0.01), std::hypot(kin, 0.01), 1e-15);
}

}  // namespace
}  // namespace stereoguide::navigation
