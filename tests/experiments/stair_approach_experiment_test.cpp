// The stair-approach Monte-Carlo runner (issue 6): reproducibility, thread independence, summary
// statistics, and the paper's claim that staged correction beats open loop.
#include "stereoguide/experiments/stair_approach_experiment.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace stereoguide::experiments {
namespace {

using navigation::MeasurementStrategy;

TEST(StairApproachExperiment, SummaryStatisticsOfKnownOutcomes) {
  std::vector<StairTrialOutcome> v(5);
  const double errs[5] = {0.01, -0.02, 0.005, 0.03, -0.001};
  for (int i = 0; i < 5; ++i) {
    v[i].clearance_error_m = errs[i];
    v[i].yaw_error_deg = i - 2.0;
    v[i].success = std::abs(errs[i]) <= 0.015;
    v[i].status = navigation::ApproachStatus::stepped_up;
  }
  const StairStrategySummary s = summarize(v);
  EXPECT_DOUBLE_EQ(s.success_rate, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.median_clearance_error_m, 0.01);
  // |errors| sorted: 0.001 0.005 0.01 0.02 0.03; p95 at position 3.8 → 0.02 + 0.8·0.01.
  EXPECT_NEAR(s.p95_clearance_error_m, 0.028, 1e-12);
  EXPECT_NEAR(s.p95_yaw_error_deg, 2.0, 1e-12);
  EXPECT_EQ(s.status_counts.at("stepped_up"), 5);
  // No trial had a blind finish: the error budget has no sample, so no number (JSON null).
  EXPECT_FALSE(s.p95_last_look_error_m.has_value());
  EXPECT_FALSE(s.p95_blind_walk_error_m.has_value());
  v[1].last_look_error_m = -0.004;
  v[3].last_look_error_m = 0.002;
  const StairStrategySummary with = summarize(v);
  ASSERT_TRUE(with.p95_last_look_error_m.has_value());
  EXPECT_NEAR(*with.p95_last_look_error_m, 0.002 + 0.95 * 0.002, 1e-12);
  StairApproachExperimentResult r;
  r.summary["staged"] = s;
  EXPECT_TRUE(to_json(r)["summary"]["staged"]["p95_last_look_error_m"].is_null());
}

TEST(StairApproachExperiment, ResultsDoNotDependOnThreadCount) {
  StairApproachExperimentConfig c;
  c.trials = 4;
  c.seed = 9;
  c.threads = 1;
  const auto one = to_json(run_stair_approach_experiment(c));
  c.threads = 3;
  const auto three = to_json(run_stair_approach_experiment(c));
  EXPECT_EQ(one["trials"], three["trials"]);
  EXPECT_EQ(one["summary"], three["summary"]);
}

TEST(StairApproachExperiment, StrategiesShareTheTrialAndStagedBeatsOpenLoop) {
  StairApproachExperimentConfig c;
  c.trials = 20;
  c.seed = 5;
  const StairApproachExperimentResult r = run_stair_approach_experiment(c);
  ASSERT_EQ(r.trials.size(), 60u);
  for (std::size_t i = 0; i + 2 < r.trials.size(); i += 3) {
    EXPECT_EQ(r.trials[i].start_distance_m, r.trials[i + 1].start_distance_m);
    EXPECT_EQ(r.trials[i].start_yaw_deg, r.trials[i + 2].start_yaw_deg);
    EXPECT_GE(r.trials[i].start_distance_m, 2.0);
    EXPECT_LE(r.trials[i].start_distance_m, 6.0);
    EXPECT_LE(std::abs(r.trials[i].start_yaw_deg), 30.0);
  }
  const auto& staged = r.summary.at("staged");
  const auto& open = r.summary.at("open_loop");
  const auto& every = r.summary.at("every_step");
  EXPECT_GE(staged.success_rate, 0.95);
  EXPECT_LE(staged.p95_clearance_error_m, 0.015);
  EXPECT_GE(every.success_rate, 0.95);
  EXPECT_GT(open.median_clearance_error_m, 3 * staged.median_clearance_error_m);
  EXPECT_LT(open.success_rate, staged.success_rate);
  EXPECT_LT(staged.mean_measurements, every.mean_measurements);
  // The markdown names the command and every strategy.
  const std::string md = to_markdown(r, "stereoguide sim stairs --trials 20 --seed 5");
  EXPECT_NE(md.find("--trials 20"), std::string::npos);
  EXPECT_NE(md.find("| staged |"), std::string::npos);
  EXPECT_FALSE(top_down_picture(r, 0).empty());
}

TEST(StairApproachExperiment, TriangulationSourceAlsoRuns) {
  StairApproachExperimentConfig c;
  c.trials = 6;
  c.seed = 3;
  c.strategies = {MeasurementStrategy::staged};
  c.source = StairMeasurementSource::triangulation;
  const StairApproachExperimentResult r = run_stair_approach_experiment(c);
  for (const auto& o : r.trials)
    EXPECT_NE(o.status, navigation::ApproachStatus::stair_not_found) << o.detail;
}

TEST(StairApproachExperiment, RenderedLoopStepsUpWithinTolerance) {
  // The full loop: ray-cast stereo pairs from the swaying head → the `stairs` detector → fusion →
  // walking; three staged trials (2.4–5.4 m starts) must all step up within the tolerances.
  StairApproachExperimentConfig c;
  c.trials = 3;
  c.seed = 1;
  c.perception = StairPerception::rendered;
  c.strategies = {MeasurementStrategy::staged};
  const StairApproachExperimentResult r = run_stair_approach_experiment(c);
  ASSERT_EQ(r.trials.size(), 3u);
  for (const StairTrialOutcome& o : r.trials) {
    EXPECT_EQ(o.status, navigation::ApproachStatus::stepped_up) << o.detail;
    EXPECT_LE(std::abs(o.clearance_error_m), 0.015) << "trial " << o.trial;
    EXPECT_LE(std::abs(o.yaw_error_deg), 2.0) << "trial " << o.trial;
    EXPECT_GT(o.blind_steps, 0);
    ASSERT_TRUE(o.last_look_error_m);
    EXPECT_LT(std::abs(*o.last_look_error_m), 0.015);
    EXPECT_GT(o.render_seconds, 0);
    EXPECT_GT(o.detect_seconds, 0);
  }
  EXPECT_EQ(to_json(r)["config"]["perception"], "rendered");
}

}  // namespace
}  // namespace stereoguide::experiments
