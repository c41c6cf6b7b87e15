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
//  3. Arm. With prediction: an intercept time t* is committed to — the earliest τ ∈ [L, horizon]
//     (L = arm latency) at which the hand can be where the ball will be, t_move(|p(t+τ) − hand|)
//     ≤ τ − L, t_move the rest-to-rest time under the arm's speed/acceleration limits — and kept
//     while it stays feasible (re-chosen every frame it would slide toward the oncoming ball and
//     send the hand head-on into it). The hand waits at p(t*); once the ball's position
//     ride-along time ahead reaches it (or the hand is within ride_along_radius_m of the ball)
//     it rides along with the ball: the target is the ball predicted L + hold_lead_frames frame
//     intervals ahead (the command's latency, and the hand's lag behind a target held for a
//     frame). Every target is led by v|v|/(2 a_max) along the ball's velocity at the target
//     time (reversed by a predicted bounce) so that the arm's braking approach arrives moving
//     with the ball. It plans again when the hand falls off the ball (a bounce it could not
//     follow) or t* becomes unreachable.
//     Without prediction: the hand chases the filtered position itself (the lag the prediction
//     removes). Targets are clamped into the arm's workspace box; a refused one keeps the last.
//     Lost (no fix for lost_timeout_s): search (see search_last_position_s); the arm holds.
//  4. Close when the ball's (predicted, or current without prediction) position at the end of
//     the closing time is within close_tolerance_m of where the hand will be then (its reported
//     position extrapolated with its velocity from the last two readings) and, with prediction,
//     the hand moves with the ball (max_relative_speed_mps); while the gripper closes the hand
//     keeps riding along (without prediction: goes to the current estimate).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>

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
  double gripper_close_time_s = 0.1;  // the gripper's closing time (a robot parameter)
  double max_intercept_horizon_s = 1.5;
  double ride_along_radius_m = 0.10;  // the hand this close to the ball: ride along at once
  // Riding along, the target leads the ball by the arm latency plus this many frame intervals:
  // a target held for one frame is on average half a frame behind the ball, and the braking
  // approach √(2 a d) adds about a quarter (sim::GraspingArm, 0.1–0.8 m/s: 0.74 frames).
  double hold_lead_frames = 0.75;
  // Close only with the hand moving with the ball (prediction): the hand's extrapolation over the
  // closing time T is off by up to |Δv| T if its transient does not persist; 0.10 m/s × 0.1 s
  // keeps that within what the 8 mm tolerance leaves of a 20 mm capture radius (measured: 0.15
  // let 1 in 600 trials miss at 0.1 and 0.5 m/s, 0.10 none; each step down costs grasps above
  // 0.7 m/s as timeouts).
  double max_relative_speed_mps = 0.10;
  double lost_timeout_s = 0.5;  // coast this long without a measurement, then drop the track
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
  robot::PanTilt joints_at_capture;       // the head's readings when the images were taken
  std::optional<Eigen::Vector3d> p_left;  // measured ball centre, left camera frame (m)
  Eigen::Matrix3d covariance_left = Eigen::Matrix3d::Identity() * 1e-6;
};

enum class GraspPhase { searching, tracking, closing, closed };
const char* to_string(GraspPhase phase);

struct GraspControlStep {
  GraspPhase phase = GraspPhase::searching;
  std::optional<Eigen::Vector3d> ball_base;  // filtered ball position at now_s
  std::optional<Eigen::Vector3d> ball_velocity_base;
  std::optional<Eigen::Vector3d> arm_target_base;  // what was commanded this frame
  std::optional<double> intercept_s;  // τ of the commanded intercept (prediction only)
  std::optional<Eigen::Vector2d>
      image_error_rad;  // (atan(x/z), atan(y/z)) of the ball, left camera
  bool measurement_used = false;
  // The close test of this frame (tracking phase): predicted |ball − hand| when the gripper would
  // have closed, and the relative speed |hand v − ball v|.
  std::optional<double> predicted_close_distance_m;
  std::optional<double> relative_speed_mps;
  bool close_commanded = false;  // the gripper was told to close this frame
};

// The constructor's precondition on options from outside the program (a Python caller): throws
// Error naming `where` and the option unless head_gain_per_s >= 0, close_tolerance_m > 0,
// max_intercept_horizon_s > 0, gripper_close_time_s >= 0, lost_timeout_s > 0 and a ball_region
// has min_xy < max_xy.
void validate_grasp_options(const GraspControllerOptions& options, const std::string& where);

class GraspController {
 public:
  GraspController(robot::PanTiltHead& head, robot::Arm& arm,
                  const GraspControllerOptions& options = {});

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
  std::optional<double> intercept_at_s_;         // the committed intercept time (prediction)
  std::optional<Eigen::Vector3d> lost_at_base_;  // where the search looks first
  std::optional<double> lost_since_s_;
};

}  // namespace stereoguide::ball
