#pragma once
// Closed loop of paper A's ball experiment (METHODS A7; issue 5 "sim grasp"): keep a moving ball
// at the image centre with a pan/tilt head and grasp it with an arm, through the robot-facing
// interfaces only (robot/pan_tilt_head.hpp, robot/arm.hpp), so the same controller drives the
// simulator and a real robot. One update() per perception frame.
//
// Frames: the head's and the arm's base frame (docs/conventions.md); the controller needs the
// neck kinematics (PanTiltHead::T_base_left) and nothing else about the robot's geometry.
//
//  1. Ball state in the base frame: a Kalman filter (ball_filter.hpp, constant velocity) fed with
//     this frame's stereo measurement mapped by T_base_left(joints at capture); coasts without one;
//     the track is dropped after lost_timeout_s.
//  2. Head (visual servo on the image error): with the ball at (x, y, z) in the left camera,
//       pan rate  = −k atan(x / z) / cos(tilt) + ω_pan,   tilt rate = −k atan(y / z) + ω_tilt,
//     k = head_gain_per_s, ω the ball's angular velocity about the camera over the next frame
//     interval h (feed-forward: r = p − c, ω_pan = Δatan2(r_y, r_x)/h, ω_tilt = Δatan2(r_z, ρ)/h,
//     ρ = |r_xy|, between the predictions at now and now + h — so a bounce at a known rim turns
//     the head when it happens, not a frame later); clamped by the head.
//     The filter state itself is reflected at a known rim (ball_region), and a fix outside the
//     gate is accepted as a manoeuvre when a velocity change explains it (BallFilter).
//  3. Arm. With prediction: the earliest intercept τ ∈ [L, horizon] (L = arm latency) at which
//     the hand can be where the ball will be, t_move(|p(t+τ) − hand|) ≤ τ − L, t_move the
//     rest-to-rest time under the arm's speed/acceleration limits; the hand goes there and waits.
//     Once the intercept is nearer than ride_along_within_s (or the hand within ride_along_radius_m
//     of the ball; the rest-to-rest time is pessimistic for a hand already moving along) the hand rides along with the ball
//     (the position predicted L ahead). The target is led by v|v|/(2 a_max) along the ball's
//     velocity so that the arm's braking approach arrives moving with the ball.
//     Without prediction: the hand chases the filtered position itself (the lag the prediction
//     removes). Targets are clamped into the arm's workspace box; a refused one keeps the last.
//     Lost (no fix for lost_timeout_s): search (see search_last_position_s); the arm holds.
//  4. Close when the ball's (predicted, or current without prediction) position at the end of
//     the closing time is within close_tolerance_m of where the hand will be then (its reported
//     position extrapolated with its velocity from the last two readings); while the gripper
//     closes the hand goes to where the ball will be when it has closed (without prediction: to
//     the current estimate).
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "stereoguide/ball/ball_filter.hpp"
#include "stereoguide/robot/arm.hpp"
#include "stereoguide/robot/pan_tilt_head.hpp"

namespace stereoguide::ball {

struct GraspControllerOptions {
  bool use_prediction = true;
  double head_gain_per_s = 12.0;
  bool head_feedforward = true;
  // Bounces and pushes are manoeuvres: a fix outside the gate re-opens the velocity instead of
  // being dropped (BallFilterOptions::manoeuvre_velocity_sigma_mps).
  BallFilterOptions filter = [] {
    BallFilterOptions f;
    f.manoeuvre_velocity_sigma_mps = 1.0;
    return f;
  }();
  double close_tolerance_m = 0.008;
  double gripper_close_time_s = 0.1;   // the gripper's closing time (a robot parameter)
  double max_intercept_horizon_s = 1.5;
  double ride_along_within_s = 0.35;   // intercept nearer than this: follow the ball instead
  double ride_along_radius_m = 0.10;   // … or the hand this close to the ball
  double max_relative_speed_mps = 0.15; // close only with the hand moving with the ball (prediction)
  double lost_timeout_s = 0.5;         // coast this long without a measurement, then drop the track
  // Search when the track is dropped: the head turns to where the ball was predicted to be (the
  // coasted estimate search_lead_s further on, folded into ball_region) for search_last_position_s,
  // then to the centre of ball_region (most of the table in view), until the perception finds the
  // ball again (its full-image re-detection). No track ever: the head holds still.
  double search_last_position_s = 0.6;
  double search_lead_s = 0.2;
  // The ball rolls on a horizontal surface (floor, table): predictions keep its height and use
  // only the horizontal velocity (the filter's vertical velocity is measurement noise).
  bool horizontal_motion = true;
  // Where the ball's centre can be (base frame x, y), e.g. a table with a rim the robot has
  // measured: predictions are reflected at its edges (an elastic bounce) instead of leaving it.
  struct Region {
    Eigen::Vector2d min_xy, max_xy;
  };
  std::optional<Region> ball_region;
};

// One frame's perception, as the ball tracker (or any sensor) delivers it.
struct BallSighting {
  double capture_time_s = 0;
  robot::PanTilt joints_at_capture;               // the head's readings when the images were taken
  std::optional<Eigen::Vector3d> p_left;          // measured ball centre, left camera frame (m)
  Eigen::Matrix3d covariance_left = Eigen::Matrix3d::Identity() * 1e-6;
};

enum class GraspPhase { searching, tracking, closing, closed };
const char* to_string(GraspPhase phase);

struct GraspControlStep {
  GraspPhase phase = GraspPhase::searching;
  std::optional<Eigen::Vector3d> ball_base;           // filtered ball position at now_s
  std::optional<Eigen::Vector3d> ball_velocity_base;
  std::optional<Eigen::Vector3d> arm_target_base;     // what was commanded this frame
  std::optional<double> intercept_s;                  // τ of the commanded intercept (prediction only)
  std::optional<Eigen::Vector2d> image_error_rad;     // (atan(x/z), atan(y/z)) of the ball, left camera
  bool measurement_used = false;
};

class GraspController {
 public:
  GraspController(robot::PanTiltHead& head, robot::Arm& arm, const GraspControllerOptions& options = {});

  // One perception frame; now_s ≥ capture_time_s is when the commands go out.
  GraspControlStep update(const BallSighting& sighting, double now_s);

  GraspPhase phase() const { return phase_; }
  const BallFilter& filter() const { return filter_; }
  const GraspControllerOptions& options() const { return options_; }

 private:
  double move_time_s(double distance_m) const;
  // Ball position h seconds after the filter's time (horizontal_motion honoured).
  Eigen::Vector3d predict_ball(double h) const;
  Eigen::Vector3d fold_into_region(Eigen::Vector3d p) const;
  void search(double now_s);

  robot::PanTiltHead& head_;
  robot::Arm& arm_;
  GraspControllerOptions options_;
  BallFilter filter_;
  std::optional<double> filter_time_s_;
  std::optional<double> last_measurement_s_;
  int gate_failures_ = 0;
  GraspPhase phase_ = GraspPhase::searching;
  std::optional<Eigen::Vector3d> last_hand_;
  std::optional<double> last_now_s_;
  std::optional<double> close_done_s_;  // when the gripper will have closed
  std::optional<Eigen::Vector3d> lost_at_base_;  // where the search looks first
  std::optional<double> lost_since_s_;
};

}  // namespace stereoguide::ball
