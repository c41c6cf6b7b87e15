#pragma once
// Stair measurement accuracy against distance, paper A Fig. 12 reproduced (issue 4; METHODS A3–A5):
// at each distance, `detections_per_distance` rendered stereo pairs (random humanoid head within
// the ranges, stair yaw ±20°, 1.5 grey-level noise, distortion on) measured three ways on
// the same images:
//  - floor_constraint: the `stairs` pipeline's monocular estimate (refined baseline ∩ ground
//  plane);
//  - triangulation: the same pipeline's ROI-SAD matched, triangulated baseline end points;
//  - sgbm_plane_fit: dense OpenCV StereoSGBM (MODE_SGBM_3WAY) on the rectified pair, reprojected
//    to 3D in the floor frame; the first riser is the vertical plane fitted (RANSAC line in the
//    floor plane, 1.5 cm band, then TLS) to the dense points of the 6 rows above the stair
//    colour's lower edge in every column; the step height = the modal (5 mm bins) height of the
//    stair-coloured points 3–15 cm behind it — distance, yaw and step height like the pipeline's.
// Plus the METHODS A4 peak-detector study on rendered stairs: the enhanced detector vs plain NMS,
// (a) missed / doubled stair edges over the accuracy scenes, (b) the smallest image separation of
// two parallel stair edges (baseline and first riser top, by shrinking the rise) that still gives
// two lines. Trials run in parallel; trial i is seeded from (seed, i).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stereoguide::experiments {

struct StairAccuracyConfig {
  std::vector<double> distances_m{1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0};
  int detections_per_distance = 9;  // paper A Fig. 12
  std::uint64_t seed = 1;
  int threads = 0;  // 0: all cores
  double noise_sigma = 1.5;
  bool sgbm = true;  // include the dense baseline
  // Separation study: rises (m) of a stair at separation_distance_m, straight ahead.
  std::vector<double> separation_rises_m{0.012, 0.016, 0.018, 0.020, 0.022, 0.024,
                                         0.026, 0.030, 0.035, 0.040, 0.050, 0.060};
  double separation_distance_m = 3.0;
};

enum class StairMethod { floor_constraint, triangulation, sgbm_plane_fit };
inline constexpr int kStairMethods = 3;
const char* to_string(StairMethod m);

struct MethodMeasurement {
  bool ok = false;
  double distance_error_m = 0, yaw_error_deg = 0;
  std::optional<double> height_error_m;
};

struct StairAccuracyTrial {
  double distance_m = 0;  // requested (scene) distance
  bool in_view = true;    // false: no head drawn saw the baseline; nothing measured
  double true_distance_m = 0, true_yaw_deg = 0, true_step_height_m = 0;
  double focal_px = 0, height_m = 0, pitch_deg = 0, baseline_m = 0;
  MethodMeasurement methods[kStairMethods];
  // Stair edges in view (baseline, riser tops) and how many each detector missed / doubled.
  int edges_in_view = 0, missed_enhanced = 0, doubled_enhanced = 0, missed_nms = 0, doubled_nms = 0;
  bool found_nms = false;
  double pipeline_ms = 0, sgbm_ms = 0;
};

struct StairAccuracyRow {  // one distance
  double distance_m = 0;
  int trials = 0;  // with the baseline in view
  int out_of_view = 0;
  int found[kStairMethods] = {0, 0, 0};
  double mean_abs_distance_pct[kStairMethods] = {0, 0, 0},
         max_abs_distance_pct[kStairMethods] = {0, 0, 0};
  double mean_abs_yaw_deg[kStairMethods] = {0, 0, 0}, max_abs_yaw_deg[kStairMethods] = {0, 0, 0};
  double mean_abs_height_mm[kStairMethods] = {0, 0, 0};
};

struct SeparationPoint {
  double rise_m = 0;
  double separation_px = 0;  // true image distance between baseline and first riser top (mid)
  bool separated_enhanced = false, separated_nms = false;  // the pipeline's gradient-window voting
  bool separated_enhanced_full_theta = false, separated_nms_full_theta = false;  // standard voting
};

struct StairAccuracyResult {
  StairAccuracyConfig config;
  std::vector<StairAccuracyTrial> trials;
  std::vector<StairAccuracyRow> rows;
  std::vector<SeparationPoint> separation;
  // Smallest separation from which on every larger one separates (nullopt: not even the largest).
  std::optional<double> min_separation_enhanced_px, min_separation_nms_px;
  std::optional<double> min_separation_enhanced_full_theta_px, min_separation_nms_full_theta_px;
  double seconds = 0;
};

StairAccuracyResult run_stair_accuracy_experiment(const StairAccuracyConfig& config);

nlohmann::json to_json(const StairAccuracyResult& result);
// Markdown tables (per distance and method; peak study), with the reproducing command.
std::string to_markdown(const StairAccuracyResult& result, const std::string& command);
// Mean |distance error| (%) against distance, one curve per method (log scale), BGR.
cv::Mat error_vs_distance_plot(const StairAccuracyResult& result, int width_px = 640,
                               int height_px = 400);

}  // namespace stereoguide::experiments
