#include "stereoguide/navigation/stair_approach.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::navigation {

const char* to_string(MeasurementStrategy s) {
  switch (s) {
    case MeasurementStrategy::open_loop: return "open_loop";
    case MeasurementStrategy::staged: return "staged";
    case MeasurementStrategy::every_step: return "every_step";
  }
  return "?";
}

const char* to_string(ApproachStatus s) {
  switch (s) {
    case ApproachStatus::stepped_up: return "stepped_up";
    case ApproachStatus::stair_not_found: return "stair_not_found";
    case ApproachStatus::stair_lost: return "stair_lost";
    case ApproachStatus::step_limit: return "step_limit";
  }
  return "?";
}

std::optional<MeasurementStrategy> strategy_from_string(const std::string& name) {
  for (auto s : {MeasurementStrategy::open_loop, MeasurementStrategy::staged, MeasurementStrategy::every_step}) {
    if (name == to_string(s)) return s;
  }
  return std::nullopt;
}

Eigen::Vector3d goal_in_body(const StairBaseline& stair_body, const robot::WalkerGeometry& geometry,
                             double target_clearance_m) {
  // Facing the riser normal n, toes (toe_forward_m ahead of the body origin) target_clearance_m
  // short of the baseline midpoint m:  goal = m − n (clearance + toe_forward), yaw = ψ_n.
  const Eigen::Vector2d g = stair_body.mid_m - stair_body.normal() * (target_clearance_m + geometry.toe_forward_m);
  return {g.x(), g.y(), stair_body.normal_yaw_rad};
}

std::optional<robot::StepCommand> plan_step(const StairBaseline& stair_body, const robot::StepLimits& limits,
                                            const robot::WalkerGeometry& geometry, const StairApproachConfig& config) {
  const Eigen::Vector3d goal = goal_in_body(stair_body, geometry, config.target_clearance_m);
  const double gx = goal.x(), gy = goal.y(), gyaw = wrap_angle_rad(goal.z());
  const double rho = std::hypot(gx, gy);
  robot::StepCommand step;
  if (rho > config.far_m) {
    // Far: turn toward the goal point; walk once roughly facing it (a humanoid's forward steps are
    // long, its side steps short).
    const double heading = std::atan2(gy, gx);
    step.turn_rad = std::clamp(heading, -limits.max_turn_rad, limits.max_turn_rad);
    if (std::abs(heading) < 0.3) step.forward_m = std::min(limits.max_forward_m, rho - 0.5 * config.far_m);
    return limits.clamp(step);
  }
  const bool arrived = std::abs(gx) < config.arrive_forward_m && std::abs(gy) < config.arrive_lateral_m &&
                       std::abs(gyaw) < config.arrive_yaw_rad;
  if (arrived) return std::nullopt;
  // Near: the goal pose is T_body_goal = step_transform(gx, gy, gyaw); split what the limits do not
  // allow in one step. Forward: equal steps so the last one lands on the goal; in the final
  // approach at most final_step_max_m each, so that the last (blind) step is short.
  if (std::abs(gx) >= config.arrive_forward_m) {
    const double max_step = gx < config.final_approach_m ? std::min(config.final_step_max_m, limits.max_forward_m)
                                                         : limits.max_forward_m;
    const double max_abs = gx >= 0 ? max_step : std::min(max_step, limits.max_backward_m);
    const double n = std::ceil(std::abs(gx) / max_abs);
    step.forward_m = gx / n;
  }
  if (std::abs(gy) >= 0.5 * config.arrive_lateral_m) {
    step.lateral_m = std::clamp(gy, -limits.max_lateral_m, limits.max_lateral_m);
  }
  if (std::abs(gyaw) >= 0.5 * config.arrive_yaw_rad) {
    step.turn_rad = std::clamp(gyaw, -limits.max_turn_rad, limits.max_turn_rad);
  }
  return limits.clamp(step);
}

namespace {

Eigen::Vector3d pose_xy_yaw(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d x_axis = T.linear().col(0);
  return {T.translation().x(), T.translation().y(), std::atan2(x_axis.y(), x_axis.x())};
}

}  // namespace

StairApproachResult approach_stair(robot::Walker& walker, const StairSensor& sensor, const StairApproachConfig& config) {
  SG_EXPECTS(config.stage_steps >= 1);
  StairApproachResult r;
  StairFilter filter(config.averaging, config.gating);
  const robot::WalkerGeometry geometry = walker.geometry();
  const robot::StepLimits limits = walker.step_limits();

  auto stair_body = [&] { return transform_baseline(walker.T_odom_body().inverse(), *filter.estimate_odom()); };

  // One sensor call from the current head pose; the measurement goes body → odom through the
  // head kinematics and the odometry (the commanded-motion compensation of METHODS A6).
  auto measure_once = [&]() -> std::optional<UpdateOutcome> {
    ++r.sensor_calls;
    const Eigen::Isometry3d T_body_camera = walker.T_body_camera();
    const std::optional<StairMeasurement> m = sensor(floor_in_camera(T_body_camera));
    if (!m) return std::nullopt;
    ++r.measurements;
    const StairBaseline s_body = baseline_in_body(*m, T_body_camera);
    const double range_m = (s_body.mid_m - T_body_camera.translation().head<2>()).norm();
    const StairBaseline s_odom = transform_baseline(walker.T_odom_body(), s_body);
    const UpdateOutcome outcome = filter.update(s_odom, range_m, T_body_camera.translation().z(), m->sigma_position_m);
    if (outcome == UpdateOutcome::gated) ++r.gated;
    return outcome;
  };

  // Point the head at the predicted baseline midpoint (+ pan offset), from the current estimate.
  auto aim_head = [&](double pan_offset_rad) {
    const StairBaseline s = stair_body();
    const Eigen::Vector3d p_cam = walker.T_body_camera().translation();
    const Eigen::Vector2d to_stair = s.mid_m - p_cam.head<2>();
    const double pan = std::atan2(to_stair.y(), to_stair.x()) + pan_offset_rad;
    const double tilt = std::atan2(p_cam.z(), std::max(to_stair.norm(), 1e-3));
    walker.point_head(pan, tilt);
  };

  auto log_entry = [&](const robot::StepCommand& c, bool measured, std::optional<UpdateOutcome> outcome) {
    r.log.push_back({pose_xy_yaw(walker.T_odom_body()), c, measured, outcome});
  };

  // --- acquisition: scan the head until the stair is found ---
  const double initial_tilt = walker.head_tilt_rad();
  std::optional<UpdateOutcome> first;
  for (double pan : config.scan_pan_rad) {
    walker.point_head(pan, initial_tilt);
    first = measure_once();
    if (first) break;
  }
  if (!first) {
    r.status = ApproachStatus::stair_not_found;
    r.detail = "no stair in any of " + std::to_string(config.scan_pan_rad.size()) + " head directions; standing still";
    log_entry({}, true, std::nullopt);
    return r;
  }
  log_entry({}, true, first);
  aim_head(0);

  const bool closed_loop = config.strategy != MeasurementStrategy::open_loop;
  bool fresh = !closed_loop;  // closed loop: measure again now that the head is aimed at the stair
  int steps_since_measurement = 0;

  while (true) {
    const StairBaseline s = stair_body();
    const std::optional<robot::StepCommand> step = plan_step(s, limits, geometry, config);
    const Eigen::Vector3d goal = goal_in_body(s, geometry, config.target_clearance_m);
    const bool in_final_approach = std::hypot(goal.x(), goal.y()) < config.final_approach_m;

    const bool due = config.strategy == MeasurementStrategy::every_step ||
                     steps_since_measurement >= config.stage_steps || in_final_approach || !step;
    if (closed_loop && !fresh && due) {
      aim_head(0);
      std::optional<UpdateOutcome> outcome = measure_once();
      // The stair left the view (or the detector missed it): stop and re-acquire around the
      // prediction; never keep walking on a stale estimate.
      for (int attempt = 0; !outcome && attempt < config.reacquire_attempts; ++attempt) {
        ++r.reacquisitions;
        for (double offset : {0.0, config.reacquire_pan_offset_rad, -config.reacquire_pan_offset_rad}) {
          aim_head(offset * (attempt + 1));
          outcome = measure_once();
          if (outcome) break;
        }
      }
      log_entry({}, true, outcome);
      if (!outcome) {
        r.status = ApproachStatus::stair_lost;
        r.detail = "stair lost after " + std::to_string(r.steps) + " steps and " +
                   std::to_string(config.reacquire_attempts) + " re-acquisition attempts; stopped";
        break;
      }
      // A gated measurement leaves the estimate as it was: still not fresh, measure again.
      fresh = *outcome != UpdateOutcome::gated;
      if (fresh) steps_since_measurement = 0;
      continue;
    }

    if (!step) {
      walker.step_up(config.step_up_forward_m, filter.estimate_odom()->step_height_m.value_or(config.default_rise_m));
      r.status = ApproachStatus::stepped_up;
      log_entry({}, false, std::nullopt);
      break;
    }
    if (r.steps >= config.max_steps) {
      r.status = ApproachStatus::step_limit;
      r.detail = "not arrived after " + std::to_string(r.steps) + " steps";
      break;
    }
    const robot::StepCommand commanded = walker.step(*step);
    log_entry(commanded, false, std::nullopt);
    filter.predict(commanded, s.mid_m.norm());
    ++r.steps;
    ++steps_since_measurement;
    fresh = false;
  }
  r.estimate_odom = filter.estimate_odom();
  return r;
}

}  // namespace stereoguide::navigation
