// The moving-ball grasp loop (issue 5 "sim grasp"): small synthetic sweeps for the statistics,
// one short rendered trial for the whole perception → control chain. Full sweeps: docs/results.md.
#include "stereoguide/experiments/grasp_experiment.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace stereoguide::experiments {
namespace {

GraspExperimentConfig synthetic_config(int trials, std::vector<double> speeds) {
  GraspExperimentConfig c;
  c.trials = trials;
  c.seed = 7;
  c.speeds_mps = std::move(speeds);
  c.perception = GraspPerception::synthetic;
  c.max_time_s = 5.0;
  return c;
}

TEST(GraspExperiment, SyntheticPredictionGraspsAHalfMetrePerSecondBallAndBeatsChasing) {
  const GraspExperimentConfig c = synthetic_config(12, {0.5});
  const GraspExperimentResult r = run_grasp_experiment(c);
  ASSERT_EQ(r.trials.size(), 24u);
  ASSERT_EQ(r.summary.size(), 2u);
  const GraspSummary& on = r.summary[0];
  const GraspSummary& off = r.summary[1];
  ASSERT_EQ(on.prediction, GraspPrediction::on);
  std::printf(
      "[grasp] synthetic 0.5 m/s: prediction on %.0f %% (median %.2f s, %.1f mm, head %.1f px), "
      "off %.0f %%\n",
      100 * on.success_rate, on.median_time_to_grasp_s.value_or(-1),
      1e3 * on.median_distance_at_close_m.value_or(-1), on.head_rms_error_px,
      100 * off.success_rate);
  EXPECT_GE(on.success_rate, 11.0 / 12.0);
  EXPECT_LT(off.success_rate, on.success_rate);
  ASSERT_TRUE(on.median_distance_at_close_m.has_value());
  EXPECT_LE(*on.median_distance_at_close_m, c.capture_radius_m);
  // The head keeps the ball near the centre, bounces included (measured ≈ 6 px; 18 px before the
  // bounce-aware feed-forward).
  EXPECT_LT(on.head_rms_error_px, 12.0);
  for (const auto& t : r.trials) {
    if (t.success) {
      ASSERT_TRUE(t.time_to_grasp_s && t.distance_at_close_m);
      EXPECT_LE(*t.distance_at_close_m, c.capture_radius_m);
    }
  }
}

// Above the 0.5 m/s: at 0.7 m/s (the arm's speed limit is 1 m/s) the hand must meet the
// ball moving with it and follow its bounces. Measured 90 % here (5 s; 600-trial sweeps, 8 s: 98 %;
// 61 % before the committed intercept, the hold lead and the lead along the post-bounce velocity).
TEST(GraspExperiment, SyntheticPredictionGraspsASevenTenthsMetrePerSecondBall) {
  const GraspExperimentConfig c = [] {
    GraspExperimentConfig k = synthetic_config(20, {0.7});
    k.predictions = {GraspPrediction::on};
    return k;
  }();
  const GraspExperimentResult r = run_grasp_experiment(c);
  ASSERT_EQ(r.summary.size(), 1u);
  std::printf("[grasp] synthetic 0.7 m/s: prediction on %.0f %% (median %.1f mm at close)\n",
              100 * r.summary[0].success_rate,
              1e3 * r.summary[0].median_distance_at_close_m.value_or(-1));
  EXPECT_GE(r.summary[0].success_rate, 0.85);
  for (const auto& t : r.trials) {
    if (!t.close) continue;
    // The close record: the controller's prediction was within its tolerance, the truth within
    // the capture radius for every grasp.
    EXPECT_LE(t.close->predicted_distance_m, c.controller.close_tolerance_m + 1e-12);
    EXPECT_GT(t.close->close_duration_s, 0.0);
    if (t.success) {
      EXPECT_LE((t.close->hand_at_close - t.close->ball_at_close).norm(), c.capture_radius_m);
    }
  }
}

TEST(GraspExperiment, ResultsDoNotDependOnTheThreadCount) {
  GraspExperimentConfig c = synthetic_config(3, {0.3, 0.8});
  c.threads = 1;
  nlohmann::json a = to_json(run_grasp_experiment(c));
  c.threads = 2;
  nlohmann::json b = to_json(run_grasp_experiment(c));
  for (auto* j : {&a, &b}) {
    j->erase("seconds");
    j->erase("threads");
    for (auto& t : (*j)["trials"]) {
      t.erase("mean_latency_ms");
      t.erase("p95_latency_ms");
    }
    for (auto& s : (*j)["summary"]) s.erase("mean_latency_ms");
  }
  EXPECT_EQ(a, b);
}

TEST(GraspExperiment, RenderedTrialTracksTheBallAndGraspsIt) {
  GraspExperimentConfig c;
  c.trials = 1;
  c.seed = 3;
  c.perception = GraspPerception::rendered;
  c.max_time_s = 4.0;
  const GraspTrialOutcome o = run_grasp_trial(c, 0, 0.3, GraspPrediction::on);
  std::printf(
      "[grasp] rendered 0.3 m/s: %s after %.2f s, %.1f mm, head RMS %.1f px, found %d/%d, tracker "
      "%.2f ms/frame\n",
      to_string(o.status), o.time_to_grasp_s.value_or(-1), 1e3 * o.distance_at_close_m.value_or(-1),
      o.head_rms_error_px, o.frames_found, o.frames, o.mean_latency_ms);
  EXPECT_TRUE(o.success) << to_string(o.status);
  EXPECT_GE(o.frames_found, o.frames - 2);  // the ball is in view from the start
  EXPECT_LT(o.head_rms_error_px, 8.0);      // measured ≈ 1.3 px
  ASSERT_FALSE(o.track.empty());
  // JSON, markdown and pictures from a one-trial result.
  GraspExperimentResult r;
  r.config = c;
  r.trials = {o};
  r.summary = {GraspSummary{0.3, GraspPrediction::on, 1, 1.0, *o.time_to_grasp_s,
                            *o.distance_at_close_m, 1, 1, 1}};
  const nlohmann::json j = to_json(r);
  for (const char* k : {"success_rate", "median_time_to_grasp_s", "median_distance_at_close_m",
                        "head_rms_error_px", "mean_latency_ms"})
    EXPECT_TRUE(j["summary"][0].contains(k)) << k;
  const std::string md = to_markdown(r, "stereoguide sim grasp --trials 1");
  EXPECT_NE(md.find("| 0.3 | on | 100 % |"), std::string::npos) << md;
  const cv::Mat overlay = grasp_track_overlay(r, 0);
  EXPECT_EQ(overlay.size(), cv::Size(640, 480));
  EXPECT_EQ(success_rate_plot(r).type(), CV_8UC3);
}

}  // namespace
}  // namespace stereoguide::experiments
