#include "stereoguide/ball/grasp_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::ball {

const char* to_string(GraspPhase p) {
  switch (p) {
    case GraspPhase::searching:
      return "searching";
    case GraspPhase::tracking:
      return "tracking";
    case GraspPhase::closing:
      return "closing";
    case GraspPhase::closed:
      return "closed";
  }
  return "?";
}

void validate_grasp_options(const GraspControllerOptions& o, const std::string& where) {
  if (!(o.head_gain_per_s >= 0)) throw Error("must be at least 0", where + ":head_gain_per_s");
  for (const auto& [v, key] : {std::pair{o.close_tolerance_m, "close_tolerance_m"},
                               {o.max_intercept_horizon_s, "max_intercept_horizon_s"},
                               {o.lost_timeout_s, "lost_timeout_s"}})
    if (!(v > 0)) throw Error("must be positive", where + ":" + key);
  if (!(o.gripper_close_time_s >= 0))
    throw Error("must be at least 0", where + ":gripper_close_time_s");
  if (o.ball_region && !(o.ball_region->min_xy.array() < o.ball_region->max_xy.array()).all())
    throw Error("needs min_xy < max_xy in x and y", where + ":ball_region");
}

GraspController::GraspController(robot::PanTiltHead& head, robot::Arm& arm,
                                 const GraspControllerOptions& options)
    : head_(head), arm_(arm), options_(options), filter_(options.filter) {
  SG_EXPECTS(options.head_gain_per_s >= 0 && options.close_tolerance_m > 0 &&
             options.max_intercept_horizon_s > 0);
}

// Rest-to-rest time over distance d with speed limit v and acceleration limit a (trapezoidal
// profile; triangular when d < v²/a).
double GraspController::move_time_s(double d) const {
  const robot::ArmLimits l = arm_.limits();
  const double v = l.max_speed_mps, a = l.max_accel_mps2;
  return d < v * v / a ? 2.0 * std::sqrt(d / a) : d / v + v / a;
}

Eigen::Vector3d GraspController::predict_ball(double h) const {
  Eigen::Vector3d p = filter_.predict_position(h);
  if (options_.horizontal_motion) {
    Eigen::Vector3d v = filter_.velocity(), a = filter_.acceleration();
    v.z() = 0;
    a.z() = 0;
    p = filter_.position() + h * v + 0.5 * h * h * a;
  }
  return fold_into_region(p);
}

Eigen::Vector3d GraspController::fold_into_region(Eigen::Vector3d p) const {
  if (options_.ball_region) {
    // Elastic bounces: fold each coordinate back into [lo, hi] (period 2 (hi − lo)).
    for (int k = 0; k < 2; ++k) {
      const double lo = options_.ball_region->min_xy(k), hi = options_.ball_region->max_xy(k),
                   L = hi - lo;
      if (!(L > 0)) continue;
      double u = std::fmod(p(k) - lo, 2 * L);
      if (u < 0) u += 2 * L;
      p(k) = lo + (u > L ? 2 * L - u : u);
    }
  }
  return p;
}

void GraspController::search(double now_s) {
  if (!lost_at_base_ || !lost_since_s_) {
    head_.command_rate({});  // never had a track: hold still, the perception searches the image
    return;
  }
  Eigen::Vector3d look_at = *lost_at_base_;
  if (options_.ball_region && now_s - *lost_since_s_ > options_.search_last_position_s)
    look_at.head<2>() = 0.5 * (options_.ball_region->min_xy + options_.ball_region->max_xy);
  head_.command_target(robot::aim_left_camera_at(head_, look_at, head_.joint_angles()));
}

GraspControlStep GraspController::update(const BallSighting& s, double now_s) {
  SG_EXPECTS(now_s >= s.capture_time_s);
  GraspControlStep out;
  if (phase_ == GraspPhase::closed) {
    out.phase = phase_;
    return out;
  }
  // 1. Ball state in the base frame at the capture time.
  const Eigen::Isometry3d T_base_left_capture = head_.T_base_left(s.joints_at_capture);
  if (filter_.initialised()) {
    filter_.predict(std::max(0.0, s.capture_time_s - *filter_time_s_));
    // A known rim: the predicted state bounces there like the ball does (position mirrored,
    // velocity reversed), so the head's feed-forward and the gate turn with the ball.
    if (options_.ball_region) {
      for (int k = 0; k < 2; ++k) {
        const double lo = options_.ball_region->min_xy(k), hi = options_.ball_region->max_xy(k);
        const double pk = filter_.position()(k), vk = filter_.velocity()(k);
        if (pk < lo && vk < 0)
          filter_.reflect(k, lo);
        else if (pk > hi && vk > 0)
          filter_.reflect(k, hi);
      }
    }
  }
  if (s.p_left) {
    const Eigen::Vector3d z = T_base_left_capture * *s.p_left;
    const Eigen::Matrix3d R =
        T_base_left_capture.linear() * s.covariance_left * T_base_left_capture.linear().transpose();
    if (!filter_.initialised()) {
      filter_.initialise(z, R);
      out.measurement_used = true;
    } else if (filter_.gate_or_manoeuvre(
                   z, R, last_measurement_s_ ? s.capture_time_s - *last_measurement_s_ : 0.0)) {
      filter_.update(z, R);
      gate_failures_ = 0;
      out.measurement_used = true;
    } else if (++gate_failures_ >= 3) {  // the track itself is wrong: restart from the sensor
      filter_.initialise(z, R);
      intercept_at_s_.reset();  // planned for the old track
      gate_failures_ = 0;
      out.measurement_used = true;
    }
    if (out.measurement_used) last_measurement_s_ = s.capture_time_s;
  }
  if (filter_.initialised()) filter_time_s_ = s.capture_time_s;
  if (filter_.initialised() &&
      (!last_measurement_s_ || s.capture_time_s - *last_measurement_s_ > options_.lost_timeout_s)) {
    // Where to look first: the estimate moved on by its velocity (the ball keeps rolling).
    lost_at_base_ = predict_ball(std::max(0.0, now_s - s.capture_time_s) + options_.search_lead_s);
    lost_since_s_ = now_s;
    filter_.reset();
    intercept_at_s_.reset();
  }
  if (!filter_.initialised()) {
    search(now_s);
    if (phase_ == GraspPhase::tracking) phase_ = GraspPhase::searching;
    out.phase = phase_;
    return out;
  }
  lost_at_base_.reset();
  lost_since_s_.reset();
  if (phase_ == GraspPhase::searching) phase_ = GraspPhase::tracking;
  const double lead = now_s - s.capture_time_s;
  const Eigen::Vector3d p_now = predict_ball(lead);
  Eigen::Vector3d v_ball = filter_.velocity();
  if (options_.horizontal_motion) v_ball.z() = 0;
  out.ball_base = p_now;
  out.ball_velocity_base = v_ball;

  // The frame interval (the time this frame's commands stay in force).
  const double frame_s =
      last_now_s_ && now_s > *last_now_s_ ? std::clamp(now_s - *last_now_s_, 0.005, 0.1) : 1.0 / 30;

  // 2. Head: visual servo on the image error of the ball at now_s, plus feed-forward.
  const robot::PanTilt q = head_.joint_angles();
  const Eigen::Isometry3d T_base_left_now = head_.T_base_left(q);
  const Eigen::Vector3d p_cam = T_base_left_now.inverse() * p_now;
  if (p_cam.z() > 0.05) {
    const double ex = std::atan(p_cam.x() / p_cam.z()), ey = std::atan(p_cam.y() / p_cam.z());
    out.image_error_rad = Eigen::Vector2d(ex, ey);
    double pan_rate = -options_.head_gain_per_s * ex / std::max(0.3, std::cos(q.tilt_rad));
    double tilt_rate = -options_.head_gain_per_s * ey;
    if (options_.head_feedforward) {
      // The direction's rate over the next frame interval h from two predictions (the bounce at
      // a known rim included, which the instantaneous ω = (r_x v_y − r_y v_x)/ρ², … misses):
      // ω_pan = Δatan2(r_y, r_x)/h, ω_tilt = Δatan2(r_z, ρ)/h, r = p − camera centre.
      const double h = frame_s;
      const Eigen::Vector3d c = T_base_left_now.translation();
      const Eigen::Vector3d r0 = p_now - c, r1 = predict_ball(lead + h) - c;
      auto pan_of = [](const Eigen::Vector3d& r) { return std::atan2(r.y(), r.x()); };
      auto tilt_of = [](const Eigen::Vector3d& r) {
        return std::atan2(r.z(), std::hypot(r.x(), r.y()));
      };
      if (std::hypot(r0.x(), r0.y()) > 1e-3 && std::hypot(r1.x(), r1.y()) > 1e-3) {
        pan_rate += std::remainder(pan_of(r1) - pan_of(r0), 2 * kPi) / h;
        tilt_rate += (tilt_of(r1) - tilt_of(r0)) / h;
      }
    }
    head_.command_rate({pan_rate, tilt_rate});
  } else {
    head_.command_rate({});
  }

  // 3. Arm target.
  const robot::ArmWorkspace ws = arm_.workspace();
  const Eigen::Vector3d hand = arm_.reported_position();
  Eigen::Vector3d hand_v = Eigen::Vector3d::Zero();
  if (last_hand_ && last_now_s_ && now_s > *last_now_s_)
    hand_v = (hand - *last_hand_) / (now_s - *last_now_s_);
  last_hand_ = hand;
  last_now_s_ = now_s;
  const double latency = arm_.limits().latency_s;
  // The hand follows a target that is held for a frame interval (the next command replaces it):
  // riding along, it lags the ball by the hold plus the braking law's own lag (measured:
  // hold_lead_frames of a frame interval), so the ride-along target leads by that much.
  const double ride_along_s = latency + options_.hold_lead_frames * frame_s;
  // Velocity matching: the arm approaches a target at the braking speed √(2 a d), so a target
  // led by d = |v|²/(2 a) along the ball's velocity makes the hand arrive moving with the ball
  // instead of stopping where the ball was. The ball's velocity at the target time, not now: a
  // bounce at the known rim before then reverses it (the lead would point over the rim).
  const double a_max = arm_.limits().max_accel_mps2;
  auto led_target = [&](double t) {
    const double eps = 1e-3;
    const Eigen::Vector3d p = predict_ball(lead + t);
    const Eigen::Vector3d v_then = (predict_ball(lead + t + eps) - p) / eps;
    return Eigen::Vector3d((p + v_then * (v_then.norm() / (2 * a_max)))
                               .cwiseMax(ws.min_base_m)
                               .cwiseMin(ws.max_base_m));
  };
  Eigen::Vector3d target = p_now;
  if (phase_ == GraspPhase::closing) {
    // Keep riding along while the gripper closes: the hand moves with the ball until it has closed.
    if (options_.use_prediction) target = led_target(ride_along_s);
  } else if (options_.use_prediction) {
    // The intercept is a time committed to, not re-chosen every frame: the earliest feasible
    // intercept of a hand waiting on the ball's path moves toward the ball as it comes, which
    // would send the hand head-on into it (a relative speed of twice the ball's, an overshoot
    // of Δv²/(2a) the arm cannot avoid). Waiting at the committed point (led by v|v|/(2a)), the
    // hand starts when the ball's ride-along position reaches it and, accelerating at a,
    // reaches the ball's speed as the ball reaches it — then it rides along.
    auto feasible = [&](double t) {
      return move_time_s((led_target(t) - hand).norm()) <= t - latency;
    };
    const double lead_m = v_ball.squaredNorm() / (2 * a_max);
    const bool riding = intercept_at_s_ && *intercept_at_s_ <= now_s + ride_along_s;
    bool plan = !intercept_at_s_;
    if (riding && (p_now - hand).norm() > options_.ride_along_radius_m + lead_m)
      plan = true;  // fell off (a bounce)
    if (!riding && intercept_at_s_ && !feasible(*intercept_at_s_ - now_s))
      plan = true;  // no longer reachable
    if (plan) {
      double tau = options_.max_intercept_horizon_s;
      for (double t = latency; t <= options_.max_intercept_horizon_s + 1e-9; t += 0.01) {
        if (feasible(t)) {
          tau = t;
          break;
        }
      }
      // Near the ball the hand rides along with it at once.
      if ((p_now - hand).norm() <= options_.ride_along_radius_m) tau = ride_along_s;
      intercept_at_s_ = now_s + tau;
    }
    const double tau = std::max(*intercept_at_s_ - now_s, ride_along_s);
    target = led_target(tau);
    out.intercept_s = tau;
  }
  target = target.cwiseMax(ws.min_base_m).cwiseMin(ws.max_base_m);
  if (!arm_.move_to(target)) out.arm_target_base = target;

  // 4. Close when the ball will be at the hand when the gripper has closed.
  if (phase_ == GraspPhase::tracking) {
    const double horizon = options_.use_prediction ? options_.gripper_close_time_s : 0.0;
    const Eigen::Vector3d p_close = predict_ball(lead + horizon);
    const Eigen::Vector3d hand_close =
        options_.use_prediction ? Eigen::Vector3d(hand + horizon * hand_v) : hand;
    out.predicted_close_distance_m = (p_close - hand_close).norm();
    out.relative_speed_mps = (hand_v - v_ball).norm();
    const bool matched =
        !options_.use_prediction || *out.relative_speed_mps <= options_.max_relative_speed_mps;
    if (matched && *out.predicted_close_distance_m <= options_.close_tolerance_m) {
      arm_.close_gripper();
      out.close_commanded = true;
      phase_ = GraspPhase::closing;
    }
  } else if (phase_ == GraspPhase::closing && arm_.gripper() == robot::GripperState::closed) {
    phase_ = GraspPhase::closed;
  }
  out.phase = phase_;
  return out;
}

}  // namespace stereoguide::ball
