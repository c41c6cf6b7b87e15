#pragma once
// Paper A's stair approach in simulation (issue 6; METHODS A5–A6): a humanoid starts 2–6 m from a
// green stair, ±30° off facing it, walks with a drifting gait (sim::SimWalker) and corrects its
// odometry by stereo measurements of the stair until it steps onto it. Compared: measurement
// strategies (open loop / staged / every step) on the same trials, and the measurement source
// (floor constraint vs triangulation).
//
// Measurements always come from the TRUE (swayed) head pose; the controller only knows its
// commanded steps and nominal head kinematics. Perception:
//  - rendered: ray-cast stereo images (sim::render_stereo) → the `stairs` pipeline (issue 4);
//  - synthetic: "SyntheticStairSensor", a clearly-labelled stand-in without images: true baseline
//    end points projected through the real lens model (sim::humanoid_head_rig()) into the true
//    cameras, Gaussian pixel noise, then the floor constraint (left ray ∩ the believed floor plane)
//    or linear triangulation. It captures the geometry of both error sources (head sway against
//    the believed floor; pixel noise over the stereo baseline) but none of the detector's failures.
//
// Success (issue 6): status stepped_up, |toe clearance − target| ≤ 1.5 cm and |yaw error| ≤ 2°,
// judged from the walker's truth at the moment of the step-up. Trial i is seeded from (seed, i);
// every strategy of a trial sees the same start pose, walker errors and noise seeds; trials run in
// parallel and results do not depend on the thread count.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/core/progress.hpp"
#include "stereoguide/navigation/stair_approach.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/walker.hpp"

namespace stereoguide::experiments {

enum class StairPerception { synthetic, rendered };
// Which of the detector's estimates is used (paper A Fig. 12 compares the first two; combined is
// the detector's inverse-variance blend). The synthetic sensor treats combined as floor_constraint.
enum class StairMeasurementSource { floor_constraint, triangulation, combined };

const char* to_string(StairPerception p);
const char* to_string(StairMeasurementSource s);
std::optional<StairPerception> stair_perception_from_string(const std::string& name);
std::optional<StairMeasurementSource> stair_source_from_string(const std::string& name);

// True when the rendered mode can run (the `stairs` pipeline is built in).
bool rendered_stair_perception_available();

struct StairApproachExperimentConfig {
  int trials = 20;
  std::uint64_t seed = 1;
  std::vector<navigation::MeasurementStrategy> strategies{
      navigation::MeasurementStrategy::open_loop, navigation::MeasurementStrategy::staged,
      navigation::MeasurementStrategy::every_step};
  StairPerception perception = StairPerception::synthetic;
  StairMeasurementSource source = StairMeasurementSource::floor_constraint;
  // Start poses: distance from the stair's baseline midpoint to the body, bearing of the robot
  // seen from the stair (off its normal), and heading offset from facing the stair.
  double min_start_distance_m = 2.0, max_start_distance_m = 6.0;
  double max_start_bearing_deg = 20.0;
  double max_start_yaw_deg = 30.0;
  // Per-trial walker systematic errors: forward scale 1 ± spread (uniform), turn bias ± spread.
  double forward_scale_spread = 0.06;
  double turn_bias_spread_deg = 0.6;
  sim::SimWalkerConfig walker{};  // base; start pose, systematic errors and seed are set per trial
  navigation::StairApproachConfig controller{};  // strategy is set per run
  double pixel_sigma_px = 0.4;                   // synthetic perception
  // Rendered perception: 1×1 samples per pixel (speed; 2×2 was not more reliable for the
  // detector, docs/navigation.md), noise σ 1 grey level, blur σ 0.5 px; the seed is set per frame
  // and only the stair's neighbourhood is rendered.
  sim::RenderOptions render{
      .supersample = 1, .noise_sigma = 1.0, .blur_sigma_px = 0.5, .seed = 0, .roi = std::nullopt};
  double success_clearance_m = 0.015;
  double success_yaw_deg = 2.0;
  int threads = 0;            // 0: hardware_concurrency
  ProgressCallback progress;  // (runs done, total runs), from worker threads; may be empty
};

struct StairTrialOutcome {
  int trial = 0;
  navigation::MeasurementStrategy strategy = navigation::MeasurementStrategy::staged;
  double start_distance_m = 0, start_yaw_deg = 0;
  navigation::ApproachStatus status = navigation::ApproachStatus::stair_not_found;
  std::string detail;
  // Truth at the stop (or where the robot stands when it gave up): signed toe clearance − target
  // (positive: short of the target), heading error, offset from the stair's centre line.
  double clearance_error_m = 0, yaw_error_deg = 0, lateral_offset_m = 0;
  int steps = 0, measurements = 0, sensor_calls = 0, gated = 0;
  bool success = false;
  // Closed-loop finish (navigation::StairApproachConfig::min_measure_distance_m): the blind steps,
  // the estimate's error at the last look (believed − true distance from the body to the baseline
  // line; + means the robot thought the stair further) and the blind walk's miss (true − planned).
  int blind_steps = 0;
  double blind_distance_m = 0;
  std::optional<double> last_look_error_m, blind_walk_error_m;
  // The walker's systematic errors and what the gait calibration learnt of them.
  double forward_scale_true = 1, forward_scale_estimated = 1, turn_bias_true_deg = 0,
         turn_bias_estimated_deg = 0;
  double render_seconds = 0, detect_seconds = 0;  // rendered perception: time in the sensor
  std::vector<Eigen::Vector2d> true_path_world;   // body positions, start to stop
  std::vector<Eigen::Vector2d> odom_path_world;   // what odometry believed (start pose anchored)
};

struct StairStrategySummary {
  int trials = 0;
  double success_rate = 0;
  double median_clearance_error_m = 0;  // of |clearance error|
  double p95_clearance_error_m = 0;
  double p95_yaw_error_deg = 0;  // of |yaw error|
  double mean_steps = 0, mean_measurements = 0;
  std::map<std::string, int> status_counts;
  // Error budget over the trials with a blind finish (nullopt, JSON null, when none): p95 of
  // |last-look error| and of |blind walk error|.
  std::optional<double> p95_last_look_error_m, p95_blind_walk_error_m;
  double render_seconds = 0, detect_seconds = 0;  // summed over the trials
  int sensor_calls = 0;
};

struct StairApproachExperimentResult {
  StairApproachExperimentConfig config;
  std::vector<StairTrialOutcome> trials;  // trial-major, then strategy in config order
  std::map<std::string, StairStrategySummary> summary;  // keyed by strategy name
  double seconds = 0;
};

StairApproachExperimentResult run_stair_approach_experiment(
    const StairApproachExperimentConfig& config);

// One trial with one strategy (exposed for tests).
StairTrialOutcome run_stair_approach_trial(const StairApproachExperimentConfig& config, int trial,
                                           navigation::MeasurementStrategy strategy);

StairStrategySummary summarize(const std::vector<StairTrialOutcome>& outcomes);

// JSON contract (issue 6): {"trials": [{trial, strategy, clearance_error_m, yaw_error_deg, steps,
// measurements, success, …}], "summary": {strategy: {success_rate, median_clearance_error_m,
// p95_clearance_error_m, p95_yaw_error_deg, …}}, "config": {…}}.
nlohmann::json to_json(const StairApproachExperimentResult& result);
// Markdown for docs/results.md: summary table, final error by start distance (table and a text
// plot); `command` reproduces it.
std::string to_markdown(const StairApproachExperimentResult& result, const std::string& command);
// Top-down picture of one trial (all its strategies): stair, true and odometry paths. BGR.
cv::Mat top_down_picture(const StairApproachExperimentResult& result, int trial, int size_px = 640);
// Rendered perception only (else empty): re-runs one trial and strings `frames` of its detector
// overlays (stairs::draw_stair_overlay: candidate box, line families, baseline, end points) side by
// side, evenly spaced from the first to the last look, each labelled with its true distance. BGR.
cv::Mat overlay_strip(const StairApproachExperimentConfig& config, int trial,
                      navigation::MeasurementStrategy strategy, int frames = 4,
                      int frame_width_px = 320);
// Final |clearance error| against start distance, one colour per strategy. BGR.
cv::Mat error_vs_distance_plot(const StairApproachExperimentResult& result, int width_px = 640,
                               int height_px = 400);

}  // namespace stereoguide::experiments
