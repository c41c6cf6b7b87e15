#pragma once
// The stair as the walking robot knows it, and the step-wise fractional averaging that stabilises
// it (METHODS A6, paper A §I). Frames: docs/conventions.md and robot/walker.hpp (body, odom,
// camera).
//
// A stair is reduced to its baseline (the bottom edge of the first riser, on the floor): the
// baseline midpoint, the riser normal pointing up the stair (away from the robot), and the width.
// It is planar (x, y, yaw) in a z-up frame whose z = 0 is the floor — body or odom; the variable
// name carries the frame (stair_body, stair_odom).
//
// METHODS A6 (interpretation kept): after step k,
//     ŝ_k = ŝ_{k−1} + a_k (s_k − ŝ_{k−1}),
// on quantities expressed in the current robot frame after compensating the robot's commanded
// motion. Compensation maps ŝ_{k−1} by T_body_k_body_{k−1} = step_transform(c_k)⁻¹. Since that map
// is rigid and the same for ŝ and s, averaging in the current body frame equals averaging in the
// odometry frame (where a still stair does not move); StairFilter keeps ŝ in odom, and
// compensate_motion() exists for the literal form (tests check both agree). Yaw is averaged on the
// circle: ψ̂ ← ψ̂ + a_k wrap(ψ_k − ψ̂).
#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <string>

#include "stereoguide/robot/walker.hpp"

namespace stereoguide::navigation {

struct StairBaseline {
  Eigen::Vector2d mid_m = Eigen::Vector2d::Zero();  // baseline midpoint (x, y), metres
  double normal_yaw_rad = 0;                        // direction of the riser normal, up the stair
  double width_m = 0;                               // distance between the end points
  std::optional<double> step_height_m;              // rise of the first step, when measured

  [[nodiscard]] Eigen::Vector2d normal() const {
    return {std::cos(normal_yaw_rad), std::sin(normal_yaw_rad)};
  }
};

// One stereo measurement of the stair (what a stair detector returns), left camera frame.
struct StairMeasurement {
  Eigen::Vector3d endpoint_a_left = Eigen::Vector3d::Zero();  // baseline end points (any order)
  Eigen::Vector3d endpoint_b_left = Eigen::Vector3d::Zero();
  std::optional<double> step_height_m;
  std::optional<double> sigma_position_m;  // 1σ of the midpoint, when the detector knows it
};

// Angle wrapped to (−π, π].
double wrap_angle_rad(double angle_rad);

// Baseline from two floor points in a z-up frame F (the normal is the perpendicular of a→b that
// points away from `viewpoint_F`, i.e. up the stair as seen by the robot).
StairBaseline baseline_from_endpoints(const Eigen::Vector3d& a_F, const Eigen::Vector3d& b_F,
                                      const Eigen::Vector3d& viewpoint_F);

// A measurement expressed in the body frame via the head kinematics T_body_camera (nominal).
StairBaseline baseline_in_body(const StairMeasurement& m, const Eigen::Isometry3d& T_body_camera);

// s_A = T_A_B · s_B for a planar (z-up, yaw-only) T_A_B; z and tilt of T_A_B are ignored.
StairBaseline transform_baseline(const Eigen::Isometry3d& T_A_B, const StairBaseline& s_B);

// Literal METHODS A6 compensation: the estimate in the body frame before a step, re-expressed in
// the body frame after the commanded step: s_new = step_transform(step)⁻¹ · s_prev.
StairBaseline compensate_motion(const StairBaseline& s_body_prev,
                                const robot::StepCommand& commanded);

// The floor plane in the left camera frame implied by the head kinematics (n·X + d = 0, n up).
struct FloorInCamera {
  Eigen::Vector3d normal_left;
  double d_m;
};
FloorInCamera floor_in_camera(const Eigen::Isometry3d& T_body_camera);

// ---------------------------------------------------------------------------------------------
// The fraction a_k.
enum class FractionRule {
  running_mean,       // a_k = 1/k (k counts accepted measurements since (re)initialisation)
  fixed,              // a_k = fixed_fraction (exponential smoothing); a_1 = 1
  variance_weighted,  // a_k = P/(P + R): P grows with commanded motion, R from the measurement's σ
                      // (a scalar Kalman gain; goes beyond the paper)
};

// The names `sim stairs --filter` takes: `paper` (the paper's step-wise fractional averaging with
// a fixed fraction), `mean` (running mean), `variance` (variance-weighted).
const char* filter_name(FractionRule rule);
std::optional<FractionRule> fraction_rule_from_filter_name(const std::string& name);

struct AveragingConfig {
  FractionRule rule = FractionRule::variance_weighted;
  double fixed_fraction = 0.5;
  // variance_weighted only: odometry error growth per commanded step, and the measurement σ when
  // the measurement carries none: σ = sigma_angle_rad · (h² + r²)/h + sigma_floor_m (the floor
  // constraint's sensitivity to a head-pitch error at camera height h and floor range r).
  double odometry_sigma_per_m = 0.05;
  double odometry_sigma_floor_m = 0.002;
  double odometry_yaw_sigma_rad = 0.01;  // per step
  double sigma_angle_rad = 0.004;
  double sigma_floor_m = 0.002;
  double sigma_yaw_rad = 0.01;  // measured yaw σ
};

// Innovation gate: a measurement whose midpoint is further than
//   max(gate_min_m, gate_relative · range) + gate_sigmas · σ_predicted
// from the estimate, or whose yaw differs by more than gate_yaw_rad, is rejected. After
// reset_after consecutive rejections the filter re-initialises on the latest measurement (the
// estimate, not the measurements, was wrong).
struct GateConfig {
  bool enabled = true;
  double gate_min_m = 0.10;
  double gate_relative = 0.08;
  double gate_sigmas = 3.0;
  double gate_yaw_rad = 0.17;  // ≈ 10°
  int reset_after = 3;
};

enum class UpdateOutcome { initialized, accepted, gated, reset };

class StairFilter {
 public:
  StairFilter(const AveragingConfig& averaging, const GateConfig& gate)
      : averaging_(averaging), gate_(gate) {}

  // The robot walked one commanded step: the estimate in odom does not move, its uncertainty
  // grows (variance_weighted only). range_m: current distance from the robot to the stair.
  void predict(const robot::StepCommand& commanded, double range_m = 0);

  // Moves the estimate by a known drift of the odometry frame: s_odom ← T_odom_drift · s_odom. A
  // walker whose steps are known to come out longer (or to turn) than commanded makes a still stair
  // appear to move in odom; the controller applies the expected drift of each step here before
  // predict() (gait_calibration.hpp), so the average does not lag behind the truth.
  void apply_drift(const Eigen::Isometry3d& T_odom_drift);

  // Fuse one measurement already expressed in odom; range_m is the floor distance from the camera
  // to the baseline midpoint (used for the gate and the default σ), camera_height_m for the σ
  // model.
  UpdateOutcome update(const StairBaseline& measured_odom, double range_m, double camera_height_m,
                       std::optional<double> sigma_position_m = std::nullopt);

  [[nodiscard]] const std::optional<StairBaseline>& estimate_odom() const { return estimate_; }
  [[nodiscard]] int accepted() const { return accepted_; }
  [[nodiscard]] int gated() const { return gated_total_; }
  // 1σ of the midpoint estimate (variance_weighted; otherwise nullopt).
  [[nodiscard]] std::optional<double> sigma_position_m() const;
  // The fraction a_k used by the last accepted update.
  [[nodiscard]] double last_fraction() const { return last_fraction_; }

 private:
  AveragingConfig averaging_;
  GateConfig gate_;
  std::optional<StairBaseline> estimate_;
  double var_position_m2_ = 0;
  double var_yaw_rad2_ = 0;
  int accepted_ = 0;  // since (re)initialisation
  int consecutive_gated_ = 0;
  int gated_total_ = 0;
  double last_fraction_ = 1;
};

}  // namespace stereoguide::navigation
