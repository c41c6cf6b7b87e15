#pragma once
// Paper A's moving-ball grasp in simulation (issue 5 "sim grasp"; METHODS A7). A red ball
// (r = 4 cm) rolls on a table with random accelerations (sim::BallMotion: a new N(0, σ²) push every
// 0.2 s, speed regulated to the nominal speed, bounces at the table's edges); a stereo head on a
// pan/tilt neck (sim::NeckHead, 10 cm baseline, 640×480) keeps it centred; an arm
// (sim::GraspingArm: reach, 1 m/s, 4 m/s², 50 ms latency, 0.1 s gripper) goes to the predicted
// intercept and closes (ball::GraspController).
//
// Perception, per 30 Hz frame, from the head's TRUE pose:
//  - rendered: sim::render_stereo at 640×480 with 1×1 supersampling (speed; the ball edge is still
//    anti-aliased by the 0.5 px blur) and noise σ = 2 grey levels, only inside a region around
//    the ball's silhouette in each camera (the rest is the scene background: nothing red there,
//    and the tracker never looks at it except in re-detection) → ball::StereoBallTracker (with the
//    head's motion between frames from its joint readings) → the stereo measurement;
//  - synthetic: "SyntheticBallSensor", a clearly-labelled stand-in without images for big sweeps:
//    the true centre projected through the real lens model into both true cameras, Gaussian pixel
//    noise σ = synthetic_pixel_sigma_px, linear triangulation; not found when the ball is not
//    wholly inside both images. It has none of the tracker's failure modes.
// The hand is not rendered (no occlusion of the ball by the gripper) and does not push the ball.
//
// Success: the true hand–ball-centre distance ≤ capture_radius_m at the instant the gripper has
// closed, within max_time_s. Trial i is seeded from (seed, i): start point, heading and the ball's
// random pushes are the same at every speed and prediction mode (common random numbers); trials
// run in parallel, results do not depend on the thread count.
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/ball/grasp_controller.hpp"
#include "stereoguide/sim/ball_motion.hpp"
#include "stereoguide/sim/grasping_arm.hpp"
#include "stereoguide/sim/neck_head.hpp"
#include "stereoguide/sim/renderer.hpp"

namespace stereoguide::experiments {

enum class GraspPerception { rendered, synthetic };
enum class GraspPrediction { on, off };
const char* to_string(GraspPerception p);
const char* to_string(GraspPrediction p);
std::optional<GraspPerception> grasp_perception_from_string(const std::string& name);
// "on", "off"; "both" gives both (in that order).
std::optional<std::vector<GraspPrediction>> grasp_predictions_from_string(const std::string& name);

struct GraspExperimentConfig {
  int trials = 20;
  std::uint64_t seed = 1;
  std::vector<double> speeds_mps{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  std::vector<GraspPrediction> predictions{GraspPrediction::on, GraspPrediction::off};
  GraspPerception perception = GraspPerception::rendered;
  double frame_rate_hz = 30;
  double processing_latency_s = 0.02;  // from capture to the commands going out
  double max_time_s = 8.0;
  double capture_radius_m = 0.02;  // success: true |hand − ball| at closing
  double ball_radius_m = 0.04;
  double table_height_m = 0.70;
  Eigen::Vector2d table_min_xy{0.35, -0.45},
      table_max_xy{0.95, 0.45};  // region of the ball's centre
  // The controller knows the table's extent (its rim, as measured once): predictions bounce there.
  bool controller_knows_table = true;
  double accel_sigma_mps2 = 0.5;
  sim::NeckHeadConfig head{};
  sim::GraspingArmConfig arm{};
  Eigen::Vector3d hand_start_m{0.35, -0.30, 0.95};
  ball::GraspControllerOptions controller{};  // use_prediction set per run
  sim::RenderOptions render{
      .supersample = 1, .noise_sigma = 2.0, .blur_sigma_px = 0.5, .seed = 0, .roi = std::nullopt};
  double synthetic_pixel_sigma_px =
      0.03;         // matches the rendered tracker's 3-D error (≈ 0.3 mm at 0.8 m)
  int threads = 0;  // 0: hardware_concurrency
};

// One frame of a trial (for the overlay picture and the tracking error).
struct GraspFrameRecord {
  double time_s = 0;
  Eigen::Vector3d ball_world;                    // truth
  Eigen::Vector3d hand_world;                    // truth
  robot::PanTilt joints;                         // at capture
  std::optional<Eigen::Vector3d> ball_estimate;  // controller's filtered ball (base = world)
  std::optional<Eigen::Vector3d> arm_target;
  bool found = false;
  double tracking_error_px = 0;  // true ball centre's projection − image centre (left camera)
};

// What the controller believed when it decided to close, against the truth then and when the
// gripper had closed: where the hand–ball error at closing comes from.
struct GraspCloseRecord {
  double decided_at_s = 0;
  double predicted_distance_m = 0;  // the controller's close test
  double relative_speed_mps = 0;    // the controller's |hand v − ball v|
  Eigen::Vector3d ball_true = Eigen::Vector3d::Zero(),
                  ball_velocity_true = Eigen::Vector3d::Zero();  // at the decision
  Eigen::Vector3d hand_true = Eigen::Vector3d::Zero(), hand_velocity_true = Eigen::Vector3d::Zero();
  Eigen::Vector3d ball_estimate = Eigen::Vector3d::Zero(),
                  ball_velocity_estimate = Eigen::Vector3d::Zero();  // the filter's
  Eigen::Vector3d ball_at_close = Eigen::Vector3d::Zero(),
                  hand_at_close = Eigen::Vector3d::Zero();  // truth, gripper closed
  double close_duration_s = 0;
  bool ball_bounced = false;  // a rim bounce between decision and closed
};

enum class GraspStatus { grasped, missed, timeout };
const char* to_string(GraspStatus s);

struct GraspTrialOutcome {
  int trial = 0;
  double speed_mps = 0;
  GraspPrediction prediction = GraspPrediction::on;
  GraspStatus status = GraspStatus::timeout;
  bool success = false;
  std::optional<double> time_to_grasp_s;      // when the gripper had closed
  std::optional<double> distance_at_close_m;  // true hand–ball distance then
  double head_rms_error_px = 0;               // frames after the first 0.5 s
  double head_max_error_px = 0;
  double mean_latency_ms = 0,
         p95_latency_ms = 0;     // perception per frame (thread CPU time, one core)
  double perception_rms_mm = 0;  // |measured − true ball centre| over found frames
  int frames = 0, frames_found = 0;
  std::optional<GraspCloseRecord> close;
  std::vector<GraspFrameRecord> track;
};

struct GraspSummary {
  double speed_mps = 0;
  GraspPrediction prediction = GraspPrediction::on;
  int trials = 0;
  double success_rate = 0;
  std::optional<double> median_time_to_grasp_s;      // of the successful trials (none: nullopt)
  std::optional<double> median_distance_at_close_m;  // of the trials that closed (none: nullopt)
  double head_rms_error_px = 0;                      // RMS over all trials' frames
  double mean_latency_ms = 0;
  double perception_rms_mm = 0;  // RMS over all trials' found frames
  double found_rate = 0;         // frames with a measurement
};

struct GraspExperimentResult {
  GraspExperimentConfig config;
  std::vector<GraspTrialOutcome> trials;  // trial-major, then speed, then prediction (config order)
  std::vector<GraspSummary> summary;      // speed-major, then prediction
  double seconds = 0;
  int threads_used = 1;
};

GraspTrialOutcome run_grasp_trial(const GraspExperimentConfig& config, int trial, double speed_mps,
                                  GraspPrediction prediction);
GraspExperimentResult run_grasp_experiment(const GraspExperimentConfig& config);

// {"config": {…}, "trials": [{trial, speed_mps, prediction, success, status, time_to_grasp_s,
//  distance_at_close_m, head_rms_error_px, mean_latency_ms, …, close: GraspCloseRecord or null
//  (vectors as [x, y, z])}], "summary": [{speed_mps,
//  prediction, success_rate, median_time_to_grasp_s, median_distance_at_close_m,
//  head_rms_error_px, mean_latency_ms, …}], "seconds"}.
nlohmann::json to_json(const GraspExperimentResult& result);
// Markdown for docs/results.md (table: success rate by speed, with and without prediction, and
// the other metrics); `command` reproduces it.
std::string to_markdown(const GraspExperimentResult& result, const std::string& command);
// Success rate against ball speed, one curve per prediction mode. BGR.
cv::Mat success_rate_plot(const GraspExperimentResult& result, int width_px = 640,
                          int height_px = 400);
// One trial's left camera view at its last frame (rendered, 1×1) with the ball's true path
// (green), the controller's estimates (red), the arm targets (yellow) and the hand path (blue)
// projected into it. `index` into result.trials. BGR 640×480.
cv::Mat grasp_track_overlay(const GraspExperimentResult& result, std::size_t index);

}  // namespace stereoguide::experiments
