// Demo stage "grasp": paper A's moving red ball (METHODS A7) — the head keeps it centred, the arm
// goes to the predicted intercept and closes; success against ball speed, with and without the
// Kalman prediction, on the same random ball paths.
#include "report/demo_stages.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/experiments/grasp_experiment.hpp"
#include "stereoguide/report/vega_charts.hpp"

namespace stereoguide::report {

StageOutput run_grasp_stage(const StageContext& context) {
  const auto dir = context.out_dir / "grasp";
  std::filesystem::create_directories(dir);
  experiments::GraspExperimentConfig config;
  config.trials = context.quick ? 4 : 10;
  config.seed = context.seed;
  config.speeds_mps =
      context.quick ? std::vector<double>{0.1, 0.5, 1.0} : std::vector<double>{0.1, 0.3, 0.5, 0.8};
  config.perception = experiments::GraspPerception::rendered;
  const auto result = experiments::run_grasp_experiment(config);
  write_stage_json(dir / "grasp.json", experiments::to_json(result));
  // The first trial with prediction at the highest speed up to 0.5 m/s: the target regime.
  std::size_t shown = 0;
  double shown_speed = -1;
  for (std::size_t i = 0; i < result.trials.size(); ++i) {
    const auto& t = result.trials[i];
    if (t.prediction == experiments::GraspPrediction::on && t.speed_mps <= 0.5 + 1e-9 &&
        t.speed_mps > shown_speed) {
      shown = i;
      shown_speed = t.speed_mps;
    }
  }
  write_image_atomically(dir / "track.png", experiments::grasp_track_overlay(result, shown));

  Table table;
  table.header = {
      "speed m/s",   "prediction", "success",   "median time s", "median |hand−ball| mm",
      "head RMS px", "3-D RMS mm", "latency ms"};
  std::vector<XYPoint> points;
  double worst_upto_half = 1.0;
  bool any_upto_half = false;
  for (const auto& s : result.summary) {
    const char* prediction = experiments::to_string(s.prediction);
    table.rows.push_back(
        {fixed(s.speed_mps, 1), prediction, fixed(s.success_rate * 100, 0) + " %",
         s.median_time_to_grasp_s ? fixed(*s.median_time_to_grasp_s, 2) : "—",
         s.median_distance_at_close_m ? fixed(*s.median_distance_at_close_m * 1000, 1) : "—",
         fixed(s.head_rms_error_px, 1), fixed(s.perception_rms_mm, 2),
         fixed(s.mean_latency_ms, 2)});
    std::string series = "prediction ";
    series += prediction;
    points.push_back({series, s.speed_mps, s.success_rate * 100});
    if (s.prediction == experiments::GraspPrediction::on && s.speed_mps <= 0.5 + 1e-9) {
      worst_upto_half = std::min(worst_upto_half, s.success_rate);
      any_upto_half = true;
    }
  }

  std::string command = "stereoguide sim grasp --trials ";
  command += std::to_string(config.trials);
  command += " --seed ";
  command += std::to_string(config.seed);
  command += " --speed-mps ";
  for (std::size_t i = 0; i < config.speeds_mps.size(); ++i) {
    if (i) command += ',';
    command += fixed(config.speeds_mps[i], 1);
  }
  command += " --prediction both --perception rendered --json grasp.json --no-results";

  Panel success;
  success.title = "Grasp success against ball speed";
  success.text =
      "The ball rolls on a table with random pushes; perception runs on rendered 640×480 stereo "
      "frames at 30 Hz "
      "(colour model, CamShift, contour fit, stereo, Kalman filter). Success: the hand within 2 cm "
      "of the ball's "
      "centre when the gripper has closed.";
  success.chart =
      Chart{xy_chart("Success rate", {"ball speed (m/s)", "success (%)"}, points, true)};
  success.table = table;
  success.commands = {command};

  Panel track;
  track.title = "One grasp, seen by the left camera";
  track.text =
      "Ball truth (green), the filter's estimates (red), the arm's targets (yellow), the hand "
      "(blue).";
  track.image = Image{"grasp/track.png", "ball track and hand path of one trial"};

  StageOutput out;
  std::string intro =
      "Paper A's second experiment: find a red ball despite colour noise, keep it centred, grasp "
      "it while "
      "it moves unpredictably. ";
  intro += std::to_string(config.trials);
  intro += " trials per speed and mode.";
  out.section = {"grasp", "Ball grasp", intro, {success, track}};
  std::string measured = "lowest success up to 0.5 m/s ";
  measured += fixed(worst_upto_half * 100, 0);
  measured += " % (prediction on, ";
  measured += std::to_string(config.trials);
  measured += " trials each)";
  out.summary_rows.push_back({"ball grasp", measured, "≥ 95 % up to 0.5 m/s",
                              verdict(any_upto_half && worst_upto_half >= 0.95)});
  out.headline = "grasp: " + measured;
  return out;
}

}  // namespace stereoguide::report
