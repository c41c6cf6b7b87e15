#pragma once
// Paper B's accuracy experiment in simulation (METHODS B3; paper B §4, Figs. 2–5): an arm holds a
// reference plate (a 3.5" floppy disk, 90 × 94 mm, rounded corners) and must bring its bottom-left
// corner onto the top-right corner of a target plate placed at random, guided by the uncalibrated
// servo loop (handeye/servo_loop.hpp) through an active stereo head (sim/active_head.hpp, 940 mm
// baseline, zoom 25–45 mm on a 2/3" 768 × 576 sensor). The camera-to-robot transform and the
// camera parameters are random per trial and never given to the controller.
//
// Errors are reported per axis in the head's frame as the paper does: X horizontal along the
// baseline (right), Y vertical (up), Z depth (away from the head), in mm; the sign is positive for
// an overshoot (the final position beyond the target in the direction the reference approached it
// from its start). expected_max_mm is the error a one-pixel image error causes at the setting's
// focal length, baseline and depth (paper's comparison line): with J = ∂(u_l, v_l, u_r)/∂(X, Y, Z)
// at a target `depth_m` ahead on the head's centre line, expected_i = Σ_j |J⁻¹_ij| · 1 px
// (each of u_l, v_l, u_r off by one pixel in the worst direction).
#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/core/progress.hpp"
#include "stereoguide/handeye/servo_loop.hpp"

namespace stereoguide::experiments {

enum class HeadMode { static_cameras, fixating };
enum class CornerMode {
  // A checker X-corner (2 × 2 squares) printed on each plate's front face near the corner being
  // brought together, found to sub-pixel in ray-cast patches (handeye::refine_xcorner): the same
  // 3-D point in both views. The task points F and T are the two X-corners.
  xcorner,
  // Paper B's target: the plates' silhouette corners in ray-cast patches (handeye::refine_corner);
  // a thick plate's silhouette corner is not one 3-D point for both cameras (side faces).
  rendered,
  analytic,  // true projections + Gaussian pixel noise (fast; for studies of the controller)
};

struct HandeyeExperimentConfig {
  int trials = 50;
  std::uint64_t seed = 1;
  std::vector<double> focal_mm{25, 35, 45};
  std::vector<HeadMode> modes{HeadMode::static_cameras, HeadMode::fixating};
  double baseline_m = 0.94;
  // The farthest target depth from the baseline (paper: up to 2050 mm). The world's start and
  // target offsets are the paper's up to 2.05 m and shrink in proportion below it (the start stays
  // in view).
  double depth_m = 2.05;
  CornerMode corners = CornerMode::xcorner;
  // The printed X-corners (CornerMode::xcorner): squares of mark_square_m, centred mark_inset_m
  // inside both edges of the corner they are near (the reference plate's bottom-left, the target
  // plate's top-right). 6 mm squares are 6.4 px at 25 mm and 2 m, more than the refiner's window.
  double mark_square_m = 0.006;
  double mark_inset_m = 0.009;
  double analytic_noise_px = 0.05;
  double start_focal_mm =
      25;  // the servo zooms in from here; a shorter final focal starts at itself
  double arm_repeatability_m = 20e-6;
  double plate_thickness_m = 0.001;
  double plate_corner_radius_m = 0.002;
  double max_plate_yaw_deg = 8;  // plates face the head ± this
  // Error-source knobs for studies of what limits the accuracy (docs/results/handeye.md, "What
  // limits the depth error"): rendered image noise (grey levels, 0–255), pan/tilt joint
  // repeatability per command (1σ, rad).
  double image_noise_grey = 1.5;
  double pan_tilt_sigma_rad = 2e-5;
  // > 0: the servo starts from the map its coarse probe (three orthogonal moves) would give on a
  // rig this much different (baseline and both focal lengths × (1 + this)) instead of probing the
  // real one: a deliberately wrong start map, for how much the feedback update matters.
  double start_map_rig_error = 0;
  // target_focal_mm and fixate are set per setting; coarse_probe_m is scaled by
  // min(1, depth_m / 2.05) so the unpredicted probe moves stay inside the tracker's patches.
  handeye::ServoConfig servo{};
  int threads = 0;            // 0: hardware_concurrency
  ProgressCallback progress;  // (trials done, total over all settings), from worker threads
};

// What changed in the world after the head was calibrated (robustness comparison, issue 7): the
// true focal lengths (relative), the baseline (relative), the right camera's pan (vergence, deg),
// and the head's pose (moved by head_shift_m in its own frame and yawed by head_yaw_deg, its joint
// commands unchanged). The uncalibrated loop runs on the changed head as it is; the calibrated
// positioning uses the calibration of the unchanged one.
struct CalibrationPerturbation {
  std::string name = "none";
  double focal_rel = 0;
  double baseline_rel = 0;
  double vergence_deg = 0;
  Eigen::Vector3d head_shift_m = Eigen::Vector3d::Zero();
  double head_yaw_deg = 0;
};

// none, focal ±2 %, baseline ±1 %, vergence ±0.5°, head moved (10 mm sideways and 1° yaw).
std::vector<CalibrationPerturbation> default_perturbations();

struct AxisStats {
  double max_pos_mm = 0, max_neg_mm = 0, mean_mm = 0, std_mm = 0, expected_max_mm = 0;
};

struct TrialOutcome {
  handeye::ServoStatus status = handeye::ServoStatus::iteration_limit;
  std::string reason;
  Eigen::Vector3d error_mm = Eigen::Vector3d::Zero();      // signed (overshoot positive), X Y Z
  Eigen::Vector3d error_raw_mm = Eigen::Vector3d::Zero();  // F − T in the head frame X Y Z
  // Where vision sent the reference point: true F before the final move + the commanded final
  // move − T (head frame X Y Z, mm, overshoot-signed like error_mm), i.e. the error without the
  // final move's execution (repeatability) error. Zero unless converged.
  Eigen::Vector3d visual_error_mm = Eigen::Vector3d::Zero();
  // The part of error_mm caused by the plates' side faces (rendered silhouettes of thick plates are
  // seen from opposite sides by the two cameras; first order through the final map, same sign
  // convention). Empty unless converged with rendered corners.
  std::optional<Eigen::Vector3d> side_face_error_mm;
  int iterations = 0, moves = 0, measurements = 0;
  std::optional<handeye::ZoomRecord> zoom;
  double k_true = 1;  // true focal ratio of the zoom (left camera)
  // Tracking error of F and T against the true projections over all measurements (px).
  double tracking_bias_px = 0, tracking_rms_px = 0;
  int tracking_samples = 0;
  // Calibrated look-then-move positioning in the same trial (robustness runs only; corners
  // measured at start_focal_mm, where F and T are both in view): F − T in the head frame X Y Z (mm)
  // after commanding the triangulated T (absolute) or moving by the triangulated T − F (relative).
  // Empty if not run or if a corner was not measured.
  std::optional<Eigen::Vector3d> calibrated_absolute_error_mm, calibrated_relative_error_mm;
};

struct SettingResult {
  double focal_mm = 0;
  HeadMode mode = HeadMode::static_cameras;
  int trials = 0;
  int converged = 0;
  std::array<AxisStats, 3> axes{};
  // Diagnostics over converged trials, per axis X Y Z (mm): F − T unsigned by approach direction
  // (a constant bias shows here as a mean; the overshoot sign of `axes` turns it into spread when
  // the approach direction varies), and the visual positioning error (TrialOutcome).
  Eigen::Vector3d raw_mean_mm = Eigen::Vector3d::Zero(), raw_std_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d visual_std_mm = Eigen::Vector3d::Zero();
  // std of the side-face part and of the error without it (error_mm − side_face_error_mm).
  Eigen::Vector3d side_face_std_mm = Eigen::Vector3d::Zero(),
                  without_side_face_std_mm = Eigen::Vector3d::Zero();
  std::map<std::string, int> status_counts;
  std::map<std::string, int> failure_reasons;  // why the trials that did not converge stopped
  double mean_iterations = 0, mean_moves = 0, mean_measurements = 0;
  double k_lens_error_rms = 0, k_image_error_rms = 0;  // relative, vs the true focal ratio
  double tracking_rms_px = 0;
  double seconds = 0;
  std::vector<TrialOutcome> outcomes;
};

struct HandeyeExperimentResult {
  HandeyeExperimentConfig config;
  std::vector<SettingResult> settings;
};

// Runs every (focal, mode) setting; trial i uses the same random world in every setting, seeded
// from (seed, i); trials run in parallel; results do not depend on the thread count.
HandeyeExperimentResult run_handeye_experiment(const HandeyeExperimentConfig& config);

// One trial (exposed for tests).
TrialOutcome run_handeye_trial(const HandeyeExperimentConfig& config, double focal_mm,
                               HeadMode mode, int trial);

// The same trial with the world changed after calibration; also runs the calibrated positioning.
TrialOutcome run_handeye_trial(const HandeyeExperimentConfig& config, double focal_mm,
                               HeadMode mode, int trial,
                               const CalibrationPerturbation& perturbation);

// Final-error summary of one method under one perturbation: 3-D |error| (mm) over the trials that
// produced a result.
struct ErrorSummary {
  int count = 0;
  double rms_mm = 0, max_mm = 0;
  Eigen::Vector3d mean_mm = Eigen::Vector3d::Zero();  // per axis X Y Z (head frame)
};

struct RobustnessRow {
  CalibrationPerturbation perturbation;
  int trials = 0;
  ErrorSummary uncalibrated;         // converged servo runs
  ErrorSummary calibrated_absolute;  // triangulate T, move there
  ErrorSummary calibrated_relative;  // triangulate F and T, move by T − F
};

struct RobustnessResult {
  HandeyeExperimentConfig config;
  double focal_mm = 0;
  std::vector<RobustnessRow> rows;
  double seconds = 0;
};

// Static cameras at config.focal_mm.back(); trial i is the same world under every perturbation.
// config.progress hears (done, trials × perturbations).
RobustnessResult run_robustness_experiment(
    const HandeyeExperimentConfig& config,
    const std::vector<CalibrationPerturbation>& perturbations);
nlohmann::json to_json(const RobustnessResult& result);
std::string to_markdown(const RobustnessResult& result, const std::string& command);

// Paper's one-pixel bound per axis (X, Y, Z; mm), see the header comment. Requires a baseline
// and depth at which the three image coordinates determine the point (the Jacobian is invertible).
std::array<double, 3> one_pixel_bound_mm(double focal_mm, double baseline_m, double depth_m);

// JSON (the CLI contract: settings[{focal_mm, mode, trials, axes{x,y,z{max_pos_mm, max_neg_mm,
// mean_mm, std_mm, expected_max_mm}}}] plus extra diagnostics).
nlohmann::json to_json(const HandeyeExperimentResult& result);
// Markdown tables and bar plots (text) for docs/results.md; `command` reproduces it.
std::string to_markdown(const HandeyeExperimentResult& result, const std::string& command);

const char* to_string(HeadMode mode);
// A focal length as given (35, 12.5), not rounded to whole millimetres; without the unit.
std::string focal_text(double focal_mm);
const char* to_string(CornerMode mode);

}  // namespace stereoguide::experiments
