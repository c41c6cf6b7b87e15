#include "stereoguide/navigation/stair_approach.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::navigation {

const char* to_string(MeasurementStrategy s) {
  switch (s) {
    case MeasurementStrategy::open_loop:
      return "open_loop";
    case MeasurementStrategy::staged:
      return "staged";
    case MeasurementStrategy::every_step:
      return "every_step";
  }
  return "?";
}

const char* to_string(ApproachStatus s) {
  switch (s) {
    case ApproachStatus::stepped_up:
      return "stepped_up";
    case ApproachStatus::stair_not_found:
      return "stair_not_found";
    case ApproachStatus::stair_lost:
      return "stair_lost";
    case ApproachStatus::step_limit:
      return "step_limit";
  }
  return "?";
}

std::optional<MeasurementStrategy> strategy_from_string(const std::string& name) {
  for (auto s : {MeasurementStrategy::open_loop, MeasurementStrategy::staged,
                 MeasurementStrategy::every_step}) {
    if (name == to_string(s)) return s;
  }
  return std::nullopt;
}

Eigen::Vector3d goal_in_body(const StairBaseline& stair_body, const robot::WalkerGeometry& geometry,
                             double target_clearance_m) {
  // Facing the riser normal n, toes (toe_forward_m ahead of the body origin) target_clearance_m
  // short of the baseline midpoint m:  goal = m − n (clearance + toe_forward), yaw = ψ_n.
  const Eigen::Vector2d g =
      stair_body.mid_m - stair_body.normal() * (target_clearance_m + geometry.toe_forward_m);
  return {g.x(), g.y(), stair_body.normal_yaw_rad};
}

std::optional<robot::StepCommand> plan_step(const StairBaseline& stair_body,
                                            const robot::StepLimits& limits,
                                            const robot::WalkerGeometry& geometry,
                                            const StairApproachConfig& config) {
  const Eigen::Vector3d goal = goal_in_body(stair_body, geometry, config.target_clearance_m);
  const double gx = goal.x(), gy = goal.y(), gyaw = wrap_angle_rad(goal.z());
  const double rho = std::hypot(gx, gy);
  robot::StepCommand step;
  if (rho > config.far_m) {
    // Far: turn toward the goal point; walk once roughly facing it (a humanoid's forward steps are
    // long, its side steps short).
    const double heading = std::atan2(gy, gx);
    step.turn_rad = std::clamp(heading, -limits.max_turn_rad, limits.max_turn_rad);
    if (std::abs(heading) < 0.3)
      step.forward_m = std::min(limits.max_forward_m, rho - 0.5 * config.far_m);
    return limits.clamp(step);
  }
  const bool arrived = std::abs(gx) < config.arrive_forward_m &&
                       std::abs(gy) < config.arrive_lateral_m &&
                       std::abs(gyaw) < config.arrive_yaw_rad;
  if (arrived) return std::nullopt;
  // Near: the goal pose is T_body_goal = step_transform(gx, gy, gyaw); split what the limits do not
  // allow in one step. Forward: equal steps so the last one lands on the goal; in the final
  // approach at most final_step_max_m each, so that the last (blind) step is short.
  if (std::abs(gx) >= config.arrive_forward_m) {
    const double max_step = gx < config.final_approach_m
                                ? std::min(config.final_step_max_m, limits.max_forward_m)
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

double measurement_sigma_m(const AveragingConfig& averaging, double camera_height_m, double range_m,
                           std::optional<double> detector_sigma_m) {
  SG_EXPECTS(camera_height_m > 0 && range_m >= 0);
  const double h = camera_height_m;
  const double kinematic =
      averaging.sigma_angle_rad * (h * h + range_m * range_m) / h + averaging.sigma_floor_m;
  const double detector = detector_sigma_m.value_or(0.0);
  return std::hypot(kinematic, detector);
}

StairApproachResult approach_stair(robot::Walker& walker, const StairSensor& sensor,
                                   const StairApproachConfig& config) {
  SG_EXPECTS(config.stage_steps >= 1 && config.min_measure_distance_m >= 0 &&
             config.final_step_max_m > 0 && config.scan_looks >= 1);
  StairApproachResult r;
  StairFilter filter(config.averaging, config.gating);
  GaitCalibration gait(config.gait);
  std::vector<robot::StepCommand> since_look;  // commanded steps since the last fresh measurement
  int looks_here = 0;                          // fresh measurements since the last step
  const robot::WalkerGeometry geometry = walker.geometry();
  const robot::StepLimits limits = walker.step_limits();

  auto stair_body = [&] {
    return transform_baseline(walker.T_odom_body().inverse(), *filter.estimate_odom());
  };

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
    const double h = T_body_camera.translation().z();
    const double sigma_m = measurement_sigma_m(config.averaging, h, range_m, m->sigma_position_m);
    const StairBaseline s_odom = transform_baseline(walker.T_odom_body(), s_body);
    const UpdateOutcome outcome = filter.update(s_odom, range_m, h, sigma_m);
    if (outcome == UpdateOutcome::gated) {
      ++r.gated;
    } else {
      gait.add(s_body, range_m, sigma_m, config.averaging.sigma_yaw_rad, since_look);
      since_look.clear();
    }
    return outcome;
  };

  // Point the head at the predicted baseline midpoint (+ pan offset), from the current estimate.
  auto aim_head = [&](double pan_offset_rad) {
    const StairBaseline s = stair_body();
    const Eigen::Vector3d p_cam = walker.T_body_camera().translation();
    const Eigen::Vector2d to_stair = s.mid_m - p_cam.head<2>();
    const double pan = std::atan2(to_stair.y(), to_stair.x()) + pan_offset_rad;
    const double tilt = std::max(config.min_follow_tilt_rad,
                                 std::atan2(p_cam.z(), std::max(to_stair.norm(), 1e-3)));
    walker.point_head(pan, tilt);
  };

  auto log_entry = [&](const robot::StepCommand& c, bool measured,
                       std::optional<UpdateOutcome> outcome) {
    r.log.push_back({pose_xy_yaw(walker.T_odom_body()), c, measured, outcome});
  };

  auto take_step = [&](const robot::StepCommand& wanted, double range_m) {
    const Eigen::Isometry3d T_odom_before = walker.T_odom_body();
    const robot::StepCommand commanded = walker.step(wanted);
    log_entry(commanded, false, std::nullopt);
    if (config.calibrate_gait) {
      // A still stair seen after the expected (not the commanded) step, in odom:
      //   s ← O · step(c) · step(t̂)⁻¹ · O⁻¹ · s,  O = T_odom_body before the step, t̂ = expected
      //   motion.
      const Eigen::Isometry3d T_drift =
          T_odom_before * robot::step_transform(commanded) *
          robot::step_transform(gait.expected_motion(commanded)).inverse() *
          T_odom_before.inverse();
      filter.apply_drift(T_drift);
    }
    filter.predict(commanded, range_m);
    since_look.push_back(commanded);
    ++r.steps;
    looks_here = 0;
  };

  // --- acquisition: scan the head until the stair is found ---
  const std::vector<double> tilts = config.scan_tilt_rad.empty()
                                        ? std::vector<double>{walker.head_tilt_rad()}
                                        : config.scan_tilt_rad;
  std::optional<UpdateOutcome> first;
  for (std::size_t i = 0; i < config.scan_pan_rad.size() && !first; ++i) {
    for (std::size_t j = 0; j < tilts.size() && !first; ++j) {
      for (int k = 0; k < config.scan_looks && !first; ++k) {
        walker.point_head(config.scan_pan_rad[i], tilts[j]);
        first = measure_once();
      }
    }
  }
  if (!first) {
    r.status = ApproachStatus::stair_not_found;
    r.detail = "no stair in " + std::to_string(r.sensor_calls) + " looks over " +
               std::to_string(config.scan_pan_rad.size() * tilts.size()) +
               " head directions; standing still";
    log_entry({}, true, std::nullopt);
    r.gait = gait.estimate();
    return r;
  }
  log_entry({}, true, first);
  aim_head(0);

  const bool closed_loop = config.strategy != MeasurementStrategy::open_loop;
  bool fresh = !closed_loop;  // closed loop: measure again now that the head is aimed at the stair
  int steps_since_measurement = 0;

  // Closed loop: how far short of the goal the last look is taken (camera min_measure_distance_m
  // from the baseline when the body faces the stair).
  auto blind_distance_m = [&] {
    if (!closed_loop || config.min_measure_distance_m <= 0) return 0.0;
    const double camera_ahead_m = walker.T_body_camera().translation().x();
    const double camera_at_goal_m =
        config.target_clearance_m + geometry.toe_forward_m - camera_ahead_m;
    return std::max(0.0, config.min_measure_distance_m - camera_at_goal_m);
  };

  while (true) {
    const double blind_m = blind_distance_m();
    StairApproachConfig phase = config;  // the measured phase heads for the last-look pose
    if (blind_m > 0) {
      phase.target_clearance_m += blind_m;
      phase.arrive_forward_m = std::max(config.arrive_forward_m, config.last_look_tolerance_m);
    }
    const StairBaseline s = stair_body();
    const std::optional<robot::StepCommand> step = plan_step(s, limits, geometry, phase);
    const Eigen::Vector3d goal = goal_in_body(s, geometry, phase.target_clearance_m);
    const bool in_final_approach = std::hypot(goal.x(), goal.y()) < config.final_approach_m;

    const bool due = config.strategy == MeasurementStrategy::every_step ||
                     steps_since_measurement >= config.stage_steps || in_final_approach || !step;
    const bool more_looks = !step && blind_m > 0 && looks_here < config.last_look_measurements;
    if (closed_loop && due && (!fresh || more_looks)) {
      aim_head(0);
      std::optional<UpdateOutcome> outcome = measure_once();
      // The stair left the view (or the detector missed it): stop and re-acquire around the
      // prediction; never keep walking on a stale estimate.
      for (int attempt = 0; !outcome && attempt < config.reacquire_attempts; ++attempt) {
        ++r.reacquisitions;
        for (double offset :
             {0.0, config.reacquire_pan_offset_rad, -config.reacquire_pan_offset_rad}) {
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
      if (fresh) {
        steps_since_measurement = 0;
        ++looks_here;
      }
      continue;
    }

    if (!step) {
      if (blind_m > 0) {
        // Blind finish from the fresh estimate at the last look: the remaining forward distance in
        // equal steps of at most final_step_max_m, the residual heading taken out on the first,
        // every step pre-corrected by the learnt gait error.
        r.last_look_body = stair_body();
        const Eigen::Vector3d g =
            goal_in_body(*r.last_look_body, geometry, config.target_clearance_m);
        const int n =
            std::max(1, static_cast<int>(std::ceil(std::abs(g.x()) / config.final_step_max_m)));
        r.blind_distance_m = g.x();
        for (int i = 0; i < n; ++i) {
          robot::StepCommand wanted{.forward_m = g.x() / n,
                                    .lateral_m = 0,
                                    .turn_rad = i == 0 ? wrap_angle_rad(g.z()) : 0.0};
          if (config.calibrate_gait) wanted = gait.correct(wanted);
          take_step(wanted, stair_body().mid_m.norm());
          ++r.blind_steps;
        }
      }
      walker.step_up(config.step_up_forward_m,
                     filter.estimate_odom()->step_height_m.value_or(config.default_rise_m));
      r.status = ApproachStatus::stepped_up;
      log_entry({}, false, std::nullopt);
      break;
    }
    if (r.steps >= config.max_steps) {
      r.status = ApproachStatus::step_limit;
      r.detail = "not arrived after " + std::to_string(r.steps) + " steps";
      break;
    }
    take_step(*step, s.mid_m.norm());
    ++steps_since_measurement;
    fresh = false;
  }
  r.estimate_odom = filter.estimate_odom();
  r.gait = gait.estimate();
  return r;
}

}  // namespace stereoguide::navigation
