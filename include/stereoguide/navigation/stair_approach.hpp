#pragma once
// Closed-loop stair approach of a humanoid (issue 6; METHODS A5–A6, paper A §I and §IV): measure
// the stair, express it in the odometry frame, fuse with step-wise fractional averaging, turn to
// face it, walk up to it, shorten the last steps so the toes stop at a set clearance from the
// riser, then step up. Frames: robot/walker.hpp; conventions: docs/conventions.md.
//
// The measurement is injected (StairSensor), so the same controller runs against synthetic noisy
// measurements in tests and against the real `stairs` pipeline on rendered (or camera) images.
//
// Faults (never walk blind, never claim success without a fresh measurement):
//  - the stair is not found at the start: scan the head over scan_pan_rad × scan_tilt_rad; none →
//    stair_not_found (the robot has not moved);
//  - a scheduled measurement fails (stair left the view): stop, re-point the head at the
//    predicted stair, retry around it; still nothing → stair_lost (the robot stands still);
//  - a measurement is an outlier: gated by StairFilter (stair_estimate.hpp).
//
// Close range: the detector needs the first riser's face, which it sees edge-on from right above
// (the head cannot look straight down either). Measured with rendered images (docs/navigation.md):
// found in 30/30 views down to 0.20 m from the camera's foot point to the baseline, 9/30 at 0.18 m.
// So the closed-loop strategies approach a "last look" pose whose camera is min_measure_distance_m
// from the baseline, align there on a fresh measurement, and walk the rest (≈ 0.2 m with the
// default geometry) on odometry in short steps, pre-corrected by the gait calibration
// (gait_calibration.hpp) learnt from the measurements of the approach. That bounded blind finish
// is the only walking on a stale estimate; a lost stair anywhere else stops the robot.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/navigation/gait_calibration.hpp"
#include "stereoguide/navigation/stair_estimate.hpp"
#include "stereoguide/robot/walker.hpp"

namespace stereoguide::navigation {

// Measures the stair from the robot's current view. `floor` is the floor plane in the left camera
// frame from the head kinematics (the ground plane a detector needs). nullopt: no stair found.
using StairSensor = std::function<std::optional<StairMeasurement>(const FloorInCamera& floor)>;

enum class MeasurementStrategy {
  open_loop,   // measure once at the start, then walk on odometry alone
  staged,      // measure every stage_steps steps (paper A), and every step in the final approach
  every_step,  // measure before every step
};

enum class ApproachStatus {
  stepped_up,       // aligned within tolerance by the controller's own (fresh) estimate; stepped up
  stair_not_found,  // never acquired: stands where it started
  stair_lost,       // lost during the approach and not re-acquired: stopped, did not step up
  step_limit,       // max_steps reached without arriving
};

const char* to_string(MeasurementStrategy s);
const char* to_string(ApproachStatus s);
std::optional<MeasurementStrategy> strategy_from_string(const std::string& name);

struct StairApproachConfig {
  MeasurementStrategy strategy = MeasurementStrategy::staged;
  int stage_steps = 4;               // K of the staged strategy
  double target_clearance_m = 0.05;  // toes → riser at the stop
  // Arrival (judged on the controller's estimate): remaining forward distance, lateral offset of
  // the body from the stair's centre line, heading error.
  double arrive_forward_m = 0.004;
  double arrive_lateral_m = 0.03;
  double arrive_yaw_rad = 0.006;  // ≈ 0.35°
  double far_m = 1.0;             // beyond: head for the goal point; within: face the stair
  double final_approach_m = 0.6;  // within: steps of at most final_step_max_m, measured
  double final_step_max_m = 0.10;
  int max_steps = 150;
  // Acquisition scan: every pan with every tilt (+ down), scan_looks images each (a fresh view:
  // noise and head sway differ); an empty tilt list keeps the head's current tilt. Beyond ≈ 5 m the
  // detector finds the stair in some image positions and not in others a few degrees away
  // (docs/navigation.md), so each pan is tried at three nearby tilts (30° ± 3.4°).
  std::vector<double> scan_pan_rad = {0.0, 0.45, -0.45, 0.9, -0.9};
  std::vector<double> scan_tilt_rad = {0.52, 0.46, 0.58};
  int scan_looks = 1;
  // The head never looks flatter than this while it follows the stair. With eye height 1.6 m,
  // 30° down keeps a stair 3–6 m away in the upper half of the image, where the detector's
  // off-plane test passes in 9–10 of 10 rendered looks; aimed at the image centre it passed in
  // 0–6 of 10 beyond 5 m (docs/navigation.md). Closer than 2.8 m the head aims at the baseline.
  double min_follow_tilt_rad = 0.52;
  int reacquire_attempts = 3;
  double reacquire_pan_offset_rad = 0.25;  // extra head offsets tried around the prediction
  double step_up_forward_m = 0.20;         // horizontal part of the step-up move
  double default_rise_m = 0.10;            // rise used for the step-up when no measurement gave one
  // Closed loop only: the closest camera-to-baseline floor distance at which the stair is measured
  // (see the file comment); the last look is taken there, within last_look_tolerance_m along the
  // normal, and the remaining distance is walked blind. 0 disables the blind finish.
  double min_measure_distance_m = 0.25;
  double last_look_tolerance_m = 0.02;
  // Fresh measurements taken standing at the last look (the head re-pointed before each, so the
  // head-sway error — the largest one at close range — averages down before the blind finish).
  int last_look_measurements = 4;
  bool calibrate_gait = true;  // pre-correct the blind steps by the learnt gait error
  GaitCalibrationConfig gait{};
  AveragingConfig averaging{};
  GateConfig gating{};
};

struct ApproachLogEntry {
  Eigen::Vector3d
      odom_xy_yaw;  // body pose in odom after this entry's step or at its measurement (x, y, yaw)
  robot::StepCommand command;  // commanded (clamped) step; zero for the final entry
  bool measured = false;
  std::optional<UpdateOutcome> outcome;
};

struct StairApproachResult {
  ApproachStatus status = ApproachStatus::stair_not_found;
  int steps = 0;         // walking steps (not counting the step-up)
  int measurements = 0;  // sensor calls that returned a stair
  int sensor_calls = 0;  // all sensor calls, including misses
  int gated = 0;
  int reacquisitions = 0;
  int blind_steps = 0;          // steps of the blind finish
  double blind_distance_m = 0;  // forward distance walked blind (planned, before gait correction)
  GaitEstimate gait;            // the gait calibration at the end
  std::optional<StairBaseline>
      last_look_body;  // closed loop: the estimate (body frame) the blind finish started from
  std::optional<StairBaseline> estimate_odom;  // final estimate
  std::vector<ApproachLogEntry> log;
  std::string detail;  // human-readable reason for a non-success status
};

// 1σ of a stair measurement as the controller uses it: the detector's own σ (image noise; 0 when
// unknown) combined with the head-kinematics error the detector cannot know about (a swaying head
// tilts the believed floor: sigma_angle_rad · (h² + r²)/h + sigma_floor_m, METHODS A3 sensitivity).
double measurement_sigma_m(const AveragingConfig& averaging, double camera_height_m, double range_m,
                           std::optional<double> detector_sigma_m);

// Runs the approach to completion (or failure) on `walker`. Precondition: the robot stands still.
StairApproachResult approach_stair(robot::Walker& walker, const StairSensor& sensor,
                                   const StairApproachConfig& config);

// Next step toward the goal pose in front of `stair_body` (exposed for tests): the goal is the body
// pose facing the stair with its toes target clearance short of the riser, centred on the stair.
// Far away: turn toward the goal point and walk; near: face the stair, correct sideways, and split
// the remaining distance into equal steps (shortening the last ones, at most final_step_max_m in
// the final approach). nullopt when already arrived.
std::optional<robot::StepCommand> plan_step(const StairBaseline& stair_body,
                                            const robot::StepLimits& limits,
                                            const robot::WalkerGeometry& geometry,
                                            const StairApproachConfig& config);

// Goal body pose (x, y, yaw) in the stair's frame of reference, expressed in the body frame.
Eigen::Vector3d goal_in_body(const StairBaseline& stair_body, const robot::WalkerGeometry& geometry,
                             double target_clearance_m);

}  // namespace stereoguide::navigation
