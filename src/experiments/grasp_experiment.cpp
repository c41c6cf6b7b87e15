#include "stereoguide/experiments/grasp_experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "stereoguide/ball/stereo_ball_tracker.hpp"
#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/monte_carlo.hpp"
#include "stereoguide/core/sample_statistics.hpp"
#include "stereoguide/geometry/triangulation.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/truth.hpp"

namespace stereoguide::experiments {
namespace {

// The humanoid head rig (640×480, f ≈ 600 px, mild distortion) with issue 5's 10 cm baseline.
StereoRig grasp_rig() {
  StereoRig rig = sim::humanoid_head_rig();
  Eigen::Isometry3d T_left_right = rig.T_left_right();
  T_left_right.translation() = Eigen::Vector3d(0.10, 0, 0);
  rig.T_right_left = T_left_right.inverse();
  return rig;
}

// Floor, a wall 8 m ahead, a light grey table whose top is at table_height_m under the ball's
// region (+ 5 cm margin), and the red ball (its position is set per frame).
sim::Scene grasp_scene(const GraspExperimentConfig& c) {
  sim::Scene scene;
  scene.wall = sim::Wall{};
  sim::Box table;
  const Eigen::Vector2d lo = c.table_min_xy.array() - (c.ball_radius_m + 0.05),
                        hi = c.table_max_xy.array() + (c.ball_radius_m + 0.05);
  table.size_m = Eigen::Vector3d(hi.x() - lo.x(), hi.y() - lo.y(), c.table_height_m);
  table.T_world_box.translation() =
      Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.5 * c.table_height_m);
  table.material = sim::Material{.albedo_rgb = {0.62, 0.6, 0.56},
                                 .texture = sim::Texture::noise,
                                 .texture_scale_m = 0.04,
                                 .texture_contrast = 0.3};
  scene.boxes.push_back(table);
  sim::Sphere ball;
  ball.radius_m = c.ball_radius_m;
  ball.center_world =
      Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0, c.table_height_m + c.ball_radius_m);
  scene.spheres.push_back(ball);
  return scene;
}

// Joint angles that point the left camera's optical axis (approximately) at p_world.
robot::PanTilt aim_at(const sim::NeckHeadConfig& h, const Eigen::Vector3d& p) {
  const Eigen::Vector3d r = p - h.neck_base_m;
  return {std::atan2(r.y(), r.x()), std::atan2(r.z(), std::hypot(r.x(), r.y()))};
}

// Region of a camera's image around the sphere's silhouette (margin_px), or an empty rect.
cv::Rect sphere_roi(const sim::Sphere& s, const BrownCamera& cam,
                    const Eigen::Isometry3d& T_world_cam, int margin_px) {
  const sim::SphereView view = sim::sphere_view(s, cam, T_world_cam);
  cv::Rect box;
  for (const auto& q : view.silhouette_px) {
    if (!q.allFinite()) continue;
    const cv::Rect p(static_cast<int>(std::floor(q.x())) - margin_px,
                     static_cast<int>(std::floor(q.y())) - margin_px, 2 * margin_px + 1,
                     2 * margin_px + 1);
    box = box.area() == 0 ? p : (box | p);
  }
  return box & cv::Rect(0, 0, cam.width, cam.height);
}

// CPU time of the calling thread (ms): one core's latency, independent of other load.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

const char* to_string(GraspPerception p) {
  return p == GraspPerception::rendered ? "rendered" : "synthetic";
}
const char* to_string(GraspPrediction p) { return p == GraspPrediction::on ? "on" : "off"; }
const char* to_string(GraspStatus s) {
  switch (s) {
    case GraspStatus::grasped:
      return "grasped";
    case GraspStatus::missed:
      return "missed";
    case GraspStatus::timeout:
      return "timeout";
  }
  return "?";
}
std::optional<GraspPerception> grasp_perception_from_string(const std::string& n) {
  if (n == "rendered") return GraspPerception::rendered;
  if (n == "synthetic") return GraspPerception::synthetic;
  return std::nullopt;
}
std::optional<std::vector<GraspPrediction>> grasp_predictions_from_string(const std::string& n) {
  if (n == "on") return std::vector<GraspPrediction>{GraspPrediction::on};
  if (n == "off") return std::vector<GraspPrediction>{GraspPrediction::off};
  if (n == "both") return std::vector<GraspPrediction>{GraspPrediction::on, GraspPrediction::off};
  return std::nullopt;
}

GraspTrialOutcome run_grasp_trial(const GraspExperimentConfig& c, int trial, double speed_mps,
                                  GraspPrediction prediction) {
  SG_EXPECTS(c.frame_rate_hz > 0 && c.processing_latency_s >= 0 &&
             c.processing_latency_s < 1.0 / c.frame_rate_hz);
  // Everything random about the trial comes from (seed, trial), not from the speed or the mode.
  std::mt19937_64 rng(trial_seed(c.seed, static_cast<std::uint64_t>(trial)));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Eigen::Vector2d inner_lo = c.table_min_xy.array() + 0.05,
                        inner_hi = c.table_max_xy.array() - 0.05;
  const Eigen::Vector2d start(inner_lo.x() + u01(rng) * (inner_hi.x() - inner_lo.x()),
                              inner_lo.y() + u01(rng) * (inner_hi.y() - inner_lo.y()));
  const double heading = 2 * kPi * u01(rng);
  const std::uint64_t ball_seed = rng(), noise_seed = rng();

  sim::BallMotionOptions bo;
  bo.radius_m = c.ball_radius_m;
  bo.surface_z_m = c.table_height_m;
  bo.start_xy = start;
  bo.heading_rad = heading;
  bo.speed_mps = speed_mps;
  bo.accel_sigma_mps2 = c.accel_sigma_mps2;
  bo.min_xy = c.table_min_xy;
  bo.max_xy = c.table_max_xy;
  bo.seed = ball_seed;
  sim::BallMotion ball(bo);

  sim::NeckHeadConfig hc = c.head;
  // The trial starts with the ball found: the left camera looks at it (not the neck axis: the
  // camera is 5 cm off it, 60 px at 0.6 m).
  hc.start = robot::aim_left_camera_at(sim::NeckHead(hc), ball.center_world(),
                                       aim_at(hc, ball.center_world()));
  sim::NeckHead head(hc);
  sim::GraspingArm arm(c.arm, c.hand_start_m);
  arm.open_gripper();
  arm.advance(c.arm.gripper_time_s);
  ball::GraspControllerOptions co = c.controller;
  co.use_prediction = prediction == GraspPrediction::on;
  co.gripper_close_time_s = c.arm.gripper_time_s;
  if (c.controller_knows_table)
    co.ball_region = ball::GraspControllerOptions::Region{c.table_min_xy, c.table_max_xy};
  ball::GraspController controller(head, arm, co);

  const StereoRig rig = grasp_rig();
  sim::Scene scene = grasp_scene(c);
  std::optional<ball::StereoBallTracker> tracker;
  if (c.perception == GraspPerception::rendered) tracker.emplace(rig);
  std::mt19937_64 noise(noise_seed);
  std::normal_distribution<double> n01(0.0, 1.0);

  GraspTrialOutcome o;
  o.trial = trial;
  o.speed_mps = speed_mps;
  o.prediction = prediction;
  const double dt = 1.0 / c.frame_rate_hz, h = 1e-3;
  double t = 0;
  bool done = false;
  // Advances the world by `span` in 1 ms steps; stops at the instant the gripper has closed.
  auto advance_world = [&](double span) {
    const int n = std::max(1, static_cast<int>(std::lround(span / h)));
    const double step = span / n;
    for (int i = 0; i < n && !done; ++i) {
      ball.step(step);
      head.advance(step);
      arm.advance(step);
      t += step;
      if (o.close && !o.close->ball_bounced) {
        const Eigen::Vector3d v = ball.velocity_world();
        const Eigen::Vector3d& v0 = o.close->ball_velocity_true;
        for (int k = 0; k < 2; ++k)
          if (v(k) * v0(k) < 0 && std::abs(v(k)) > 0.02 && std::abs(v0(k)) > 0.02)
            o.close->ball_bounced = true;
      }
      if (controller.phase() == ball::GraspPhase::closing &&
          arm.gripper() == robot::GripperState::closed) {
        done = true;
        const double d = (arm.reported_position() - ball.center_world()).norm();
        o.time_to_grasp_s = t;
        o.distance_at_close_m = d;
        if (o.close) {
          o.close->ball_at_close = ball.center_world();
          o.close->hand_at_close = arm.reported_position();
          o.close->close_duration_s = t - o.close->decided_at_s;
        }
        o.success = d <= c.capture_radius_m;
        o.status = o.success ? GraspStatus::grasped : GraspStatus::missed;
      }
    }
  };

  std::optional<Eigen::Isometry3d> T_world_left_prev;
  std::vector<double> latencies_ms, head_err2, meas_err2;
  std::uint64_t frame = 0;
  while (!done && t < c.max_time_s) {
    const double t_capture = t;
    GraspFrameRecord rec;
    rec.time_s = t_capture;
    rec.joints = head.joint_angles();
    rec.ball_world = ball.center_world();
    rec.hand_world = arm.reported_position();
    const Eigen::Isometry3d T_world_left = head.T_base_left(rec.joints);
    const Eigen::Isometry3d T_world_right = T_world_left * rig.T_left_right();
    const Eigen::Vector3d p_left_true = T_world_left.inverse() * rec.ball_world;
    rec.tracking_error_px = p_left_true.z() > 1e-3
                                ? std::hypot(rig.left.fx * p_left_true.x() / p_left_true.z(),
                                             rig.left.fy * p_left_true.y() / p_left_true.z())
                                : 1e3;
    if (t_capture >= 0.5) head_err2.push_back(rec.tracking_error_px * rec.tracking_error_px);

    ball::BallSighting sighting;
    sighting.capture_time_s = t_capture;
    sighting.joints_at_capture = rec.joints;
    const double w0 = thread_cpu_ms();
    if (tracker) {
      scene.spheres[0].center_world = rec.ball_world;
      sim::RenderOptions ro = c.render;
      ro.seed = noise_seed + 2 * frame;
      const cv::Rect roi_l = sphere_roi(scene.spheres[0], rig.left, T_world_left, 24);
      const cv::Rect roi_r = sphere_roi(scene.spheres[0], rig.right, T_world_right, 24);
      ro.roi = roi_l.area() > 0 ? roi_l : cv::Rect(0, 0, 1, 1);
      const cv::Mat left = sim::render_view(scene, rig.left, T_world_left, ro);
      ro.roi = roi_r.area() > 0 ? roi_r : cv::Rect(0, 0, 1, 1);
      ro.seed += 1;
      const cv::Mat right = sim::render_view(scene, rig.right, T_world_right, ro);
      const Eigen::Isometry3d T_cur_prev =
          T_world_left.inverse() * T_world_left_prev.value_or(T_world_left);
      const double w1 = thread_cpu_ms();  // perception latency: the tracker only, not the renderer
      const ball::BallFrame f = tracker->process(left, right, t_capture, T_cur_prev);
      latencies_ms.push_back(thread_cpu_ms() - w1);
      if (f.found()) {
        sighting.p_left = f.measurement->sphere.center_left;
        sighting.covariance_left = f.measurement->sphere.covariance_left;
      }
    } else {
      // SyntheticBallSensor: true centre → both true cameras → pixel noise → triangulation.
      const Eigen::Vector3d p_right_true = rig.T_right_left * p_left_true;
      const auto ql = rig.left.project_if_in_front(p_left_true);
      const auto qr = rig.right.project_if_in_front(p_right_true);
      const double r_px = p_left_true.z() > 0 ? rig.left.fx * c.ball_radius_m / p_left_true.z() : 0;
      if (ql && qr && rig.left.contains(*ql, r_px) && rig.right.contains(*qr, r_px)) {
        const double s = c.synthetic_pixel_sigma_px;
        const Eigen::Vector2d nl(s * n01(noise), s * n01(noise)),
            nr(s * n01(noise), s * n01(noise));
        if (const auto p = triangulate_linear(rig, *ql + nl, *qr + nr)) {
          sighting.p_left = p->p_left;
          sighting.covariance_left = triangulation_covariance(rig, p->p_left, std::max(s, 0.05));
        }
      }
      latencies_ms.push_back(thread_cpu_ms() - w0);
    }
    rec.found = sighting.p_left.has_value();
    if (rec.found) meas_err2.push_back((*sighting.p_left - p_left_true).squaredNorm());
    o.frames_found += rec.found;
    ++o.frames;
    T_world_left_prev = T_world_left;

    advance_world(c.processing_latency_s);
    if (!done) {
      const ball::GraspControlStep step = controller.update(sighting, t);
      if (step.close_commanded) {
        GraspCloseRecord cr;
        cr.decided_at_s = t;
        cr.predicted_distance_m = step.predicted_close_distance_m.value_or(0);
        cr.relative_speed_mps = step.relative_speed_mps.value_or(0);
        cr.ball_true = ball.center_world();
        cr.ball_velocity_true = ball.velocity_world();
        cr.hand_true = arm.reported_position();
        cr.hand_velocity_true = arm.velocity_mps();
        cr.ball_estimate = step.ball_base.value_or(Eigen::Vector3d::Zero());
        cr.ball_velocity_estimate = step.ball_velocity_base.value_or(Eigen::Vector3d::Zero());
        o.close = cr;
      }
      rec.ball_estimate = step.ball_base;
      rec.arm_target = step.arm_target_base;
      advance_world(t_capture + dt - t);
    }
    o.track.push_back(rec);
    ++frame;
  }
  if (!head_err2.empty()) {
    double s = 0;
    for (double e : head_err2) s += e;
    o.head_rms_error_px = std::sqrt(s / static_cast<double>(head_err2.size()));
    o.head_max_error_px = std::sqrt(*std::max_element(head_err2.begin(), head_err2.end()));
  }
  if (!meas_err2.empty()) {
    double s = 0;
    for (double e : meas_err2) s += e;
    o.perception_rms_mm = 1e3 * std::sqrt(s / static_cast<double>(meas_err2.size()));
  }
  if (!latencies_ms.empty()) {
    double s = 0;
    for (double l : latencies_ms) s += l;
    o.mean_latency_ms = s / static_cast<double>(latencies_ms.size());
    o.p95_latency_ms = percentile(latencies_ms, 0.95).value_or(0);
  }
  return o;
}

GraspExperimentResult run_grasp_experiment(const GraspExperimentConfig& c) {
  SG_EXPECTS(c.trials >= 0 && !c.speeds_mps.empty() && !c.predictions.empty());
  for (double s : c.speeds_mps)
    if (!(s >= 0 && s <= 5)) throw Error("ball speed must lie in [0, 5] m/s", "speeds_mps");
  const auto t0 = std::chrono::steady_clock::now();
  GraspExperimentResult r;
  r.config = c;
  const std::size_t ns = c.speeds_mps.size(), np = c.predictions.size();
  const std::size_t per_trial = ns * np, jobs = static_cast<std::size_t>(c.trials) * per_trial;
  r.threads_used = trial_thread_count(c.threads, static_cast<int>(jobs));
  // One job per (trial, speed, prediction); the trial's randomness comes from (seed, trial).
  r.trials = run_trials(static_cast<int>(jobs), c.threads, c.seed, [&](const Trial& job) {
               const auto j = static_cast<std::size_t>(job.index);
               const std::size_t in = j % per_trial;
               return run_grasp_trial(c, static_cast<int>(j / per_trial), c.speeds_mps[in / np],
                                      c.predictions[in % np]);
             }).value();
  for (std::size_t si = 0; si < ns; ++si) {
    for (std::size_t pi = 0; pi < np; ++pi) {
      GraspSummary s;
      s.speed_mps = c.speeds_mps[si];
      s.prediction = c.predictions[pi];
      std::vector<double> times, dists;
      double err2 = 0, lat = 0, meas2 = 0;
      long err_n = 0, frames = 0, found = 0;
      int ok = 0;
      for (std::size_t j = si * np + pi; j < jobs; j += per_trial) {
        const GraspTrialOutcome& o = r.trials[j];
        ++s.trials;
        ok += o.success;
        if (o.success && o.time_to_grasp_s) times.push_back(*o.time_to_grasp_s);
        if (o.distance_at_close_m) dists.push_back(*o.distance_at_close_m);
        for (const auto& f : o.track) {
          if (f.time_s >= 0.5) {
            err2 += f.tracking_error_px * f.tracking_error_px;
            ++err_n;
          }
        }
        lat += o.mean_latency_ms;
        meas2 += o.perception_rms_mm * o.perception_rms_mm * o.frames_found;
        frames += o.frames;
        found += o.frames_found;
      }
      if (s.trials > 0) {
        s.success_rate = static_cast<double>(ok) / s.trials;
        s.mean_latency_ms = lat / s.trials;
      }
      s.median_time_to_grasp_s = percentile(times, 0.5);
      s.median_distance_at_close_m = percentile(dists, 0.5);
      s.head_rms_error_px = err_n > 0 ? std::sqrt(err2 / static_cast<double>(err_n)) : 0;
      s.perception_rms_mm = found > 0 ? std::sqrt(meas2 / static_cast<double>(found)) : 0;
      s.found_rate = frames > 0 ? static_cast<double>(found) / static_cast<double>(frames) : 0;
      r.summary.push_back(s);
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {
nlohmann::json vec_json(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}
nlohmann::json close_json(const std::optional<GraspCloseRecord>& c) {
  if (!c) return nullptr;
  return {{"decided_at_s", c->decided_at_s},
          {"predicted_distance_m", c->predicted_distance_m},
          {"relative_speed_mps", c->relative_speed_mps},
          {"ball_true_m", vec_json(c->ball_true)},
          {"ball_velocity_true_mps", vec_json(c->ball_velocity_true)},
          {"hand_true_m", vec_json(c->hand_true)},
          {"hand_velocity_true_mps", vec_json(c->hand_velocity_true)},
          {"ball_estimate_m", vec_json(c->ball_estimate)},
          {"ball_velocity_estimate_mps", vec_json(c->ball_velocity_estimate)},
          {"ball_at_close_m", vec_json(c->ball_at_close)},
          {"hand_at_close_m", vec_json(c->hand_at_close)},
          {"close_duration_s", c->close_duration_s},
          {"ball_bounced", c->ball_bounced}};
}
}  // namespace

nlohmann::json to_json(const GraspExperimentResult& r) {
  auto opt = [](const std::optional<double>& v) -> nlohmann::json {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json trials = nlohmann::json::array();
  for (const GraspTrialOutcome& o : r.trials) {
    trials.push_back({{"trial", o.trial},
                      {"speed_mps", o.speed_mps},
                      {"prediction", to_string(o.prediction)},
                      {"success", o.success},
                      {"status", to_string(o.status)},
                      {"time_to_grasp_s", opt(o.time_to_grasp_s)},
                      {"distance_at_close_m", opt(o.distance_at_close_m)},
                      {"head_rms_error_px", o.head_rms_error_px},
                      {"head_max_error_px", o.head_max_error_px},
                      {"mean_latency_ms", o.mean_latency_ms},
                      {"p95_latency_ms", o.p95_latency_ms},
                      {"perception_rms_mm", o.perception_rms_mm},
                      {"frames", o.frames},
                      {"frames_found", o.frames_found},
                      {"close", close_json(o.close)}});
  }
  nlohmann::json summary = nlohmann::json::array();
  for (const GraspSummary& s : r.summary) {
    summary.push_back({{"speed_mps", s.speed_mps},
                       {"prediction", to_string(s.prediction)},
                       {"trials", s.trials},
                       {"success_rate", s.success_rate},
                       {"median_time_to_grasp_s", opt(s.median_time_to_grasp_s)},
                       {"median_distance_at_close_m", opt(s.median_distance_at_close_m)},
                       {"head_rms_error_px", s.head_rms_error_px},
                       {"mean_latency_ms", s.mean_latency_ms},
                       {"perception_rms_mm", s.perception_rms_mm},
                       {"found_rate", s.found_rate}});
  }
  const GraspExperimentConfig& c = r.config;
  nlohmann::json predictions = nlohmann::json::array();
  for (GraspPrediction p : c.predictions) predictions.push_back(to_string(p));
  nlohmann::json config = {{"trials", c.trials},
                           {"seed", c.seed},
                           {"speeds_mps", c.speeds_mps},
                           {"predictions", predictions},
                           {"perception", to_string(c.perception)},
                           {"frame_rate_hz", c.frame_rate_hz},
                           {"processing_latency_s", c.processing_latency_s},
                           {"max_time_s", c.max_time_s},
                           {"capture_radius_m", c.capture_radius_m},
                           {"close_tolerance_m", c.controller.close_tolerance_m},
                           {"ball_radius_m", c.ball_radius_m},
                           {"accel_sigma_mps2", c.accel_sigma_mps2},
                           {"arm_max_speed_mps", c.arm.limits.max_speed_mps},
                           {"arm_max_accel_mps2", c.arm.limits.max_accel_mps2},
                           {"arm_latency_s", c.arm.limits.latency_s},
                           {"gripper_time_s", c.arm.gripper_time_s},
                           {"head_max_rate_radps", c.head.limits.max_rate_radps},
                           {"render_supersample", c.render.supersample},
                           {"synthetic_pixel_sigma_px", c.synthetic_pixel_sigma_px}};
  return {{"config", config},
          {"trials", trials},
          {"summary", summary},
          {"seconds", r.seconds},
          {"threads", r.threads_used}};
}

std::string to_markdown(const GraspExperimentResult& r, const std::string& command) {
  const GraspExperimentConfig& c = r.config;
  std::ostringstream md;
  md << std::fixed << std::setprecision(2);
  md << "Moving-ball grasp (docs/methods.md A7): " << c.trials
     << " trials per speed and mode, seed " << c.seed << ", perception `" << to_string(c.perception)
     << "`"
     << (c.perception == GraspPerception::rendered
             ? " (ray-cast 640×480 stereo, 1×1 supersampling, noise σ 2, blur 0.5 px → `ball` "
               "tracker)"
             : " (SyntheticBallSensor: true centre through the lens model + pixel noise, no images "
               "— not the tracker)")
     << ". Ball r = " << std::setprecision(0) << c.ball_radius_m * 100
     << " cm on a table, random pushes σ " << std::setprecision(1) << c.accel_sigma_mps2
     << " m/s² every 0.2 s, bounces at the edges; head " << std::setprecision(0) << c.frame_rate_hz
     << " Hz, ≤ " << std::setprecision(1) << c.head.limits.max_rate_radps << " rad/s; arm ≤ "
     << c.arm.limits.max_speed_mps << " m/s, " << c.arm.limits.max_accel_mps2 << " m/s², latency "
     << std::setprecision(0) << c.arm.limits.latency_s * 1000 << " ms, gripper "
     << c.arm.gripper_time_s * 1000 << " ms, processing latency " << c.processing_latency_s * 1000
     << " ms. Success: true hand–ball distance ≤ " << c.capture_radius_m * 1000
     << " mm when the gripper has closed, within " << c.max_time_s << " s. Run time "
     << std::setprecision(1) << r.seconds << " s on " << r.threads_used << " threads.\n\n";
  md << "    " << command << "\n\n";
  // Success rate against speed, the modes side by side (the table behind the plot).
  md << "| speed (m/s) |";
  for (GraspPrediction p : c.predictions) md << " success, prediction " << to_string(p) << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < c.predictions.size(); ++i) md << "---|";
  md << "\n";
  for (double speed : c.speeds_mps) {
    md << "| " << std::setprecision(1) << speed << " |";
    for (GraspPrediction p : c.predictions) {
      for (const GraspSummary& s : r.summary)
        if (s.speed_mps == speed && s.prediction == p)
          md << " " << std::setprecision(0) << s.success_rate * 100 << " % |";
    }
    md << "\n";
  }
  md << "\nAll metrics (time to grasp: successful trials; distance at close: trials that closed; "
        "head error: "
        "true ball centre's distance from the image centre, frames after the first 0.5 s; "
        "perception: CPU time "
        "of one tracking step per frame, not the rendering):\n\n";
  auto or_dash = [](const std::optional<double>& v, int precision, double scale) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(precision);
    if (v) {
      o << *v * scale;
    } else {
      o << "–";
    }
    return o.str();
  };
  md << "| speed (m/s) | prediction | success | median time to grasp (s) | median \\|hand − "
        "ball\\| at close (mm) | head "
        "RMS error (px) | frames found | perception (ms/frame) "
        "|\n|---|---|---|---|---|---|---|---|\n";
  for (const GraspSummary& s : r.summary) {
    md << "| " << std::setprecision(1) << s.speed_mps << " | " << to_string(s.prediction) << " | "
       << std::setprecision(0) << s.success_rate * 100 << " % | "
       << or_dash(s.median_time_to_grasp_s, 2, 1) << " | "
       << or_dash(s.median_distance_at_close_m, 1, 1000) << " | " << std::setprecision(1)
       << s.head_rms_error_px << " | " << std::setprecision(1) << s.found_rate * 100 << " % | "
       << std::setprecision(2) << s.mean_latency_ms << " |\n";
  }
  // Target check (issue 5): ≥ 95 % up to 0.5 m/s with prediction.
  double worst = 1.0;
  bool any = false;
  for (const GraspSummary& s : r.summary) {
    if (s.prediction == GraspPrediction::on && s.speed_mps <= 0.5 + 1e-9) {
      worst = std::min(worst, s.success_rate);
      any = true;
    }
  }
  if (any) {
    md << "\nTarget (≥ 95 % up to 0.5 m/s, with prediction): lowest " << std::setprecision(0)
       << worst * 100 << " % — " << (worst >= 0.95 ? "met" : "not met") << ".\n";
  }
  return md.str();
}

namespace {
const cv::Scalar kModeColour[2] = {{40, 150, 40}, {40, 40, 210}};  // on: green, off: red (BGR)
}

cv::Mat success_rate_plot(const GraspExperimentResult& r, int width_px, int height_px) {
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 55, right = 20, top = 20, bottom = 50;
  double x0 = 0, x1 = 1.0;
  for (double s : r.config.speeds_mps) x1 = std::max(x1, s);
  auto to_px = [&](double speed, double rate) {
    return cv::Point(left + static_cast<int>((speed - x0) / (x1 - x0) * (width_px - left - right)),
                     height_px - bottom - static_cast<int>(rate * (height_px - top - bottom)));
  };
  cv::rectangle(img, to_px(x0, 1), to_px(x1, 0), cv::Scalar(0, 0, 0), 1);
  for (double g : {0.25, 0.5, 0.75, 0.95})
    cv::line(img, to_px(x0, g), to_px(x1, g), cv::Scalar(220, 220, 220), 1);
  cv::putText(img, "95%", to_px(x0, 0.95) + cv::Point(-40, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(100, 100, 100));
  cv::putText(img, "100%", to_px(x0, 1) + cv::Point(-45, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(0, 0, 0));
  cv::putText(img, "0", to_px(x0, 0) + cv::Point(-15, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(0, 0, 0));
  for (double s = 0; s <= x1 + 1e-9; s += 0.2) {
    std::ostringstream l;
    l << std::fixed << std::setprecision(1) << s;
    cv::putText(img, l.str(), to_px(s, 0) + cv::Point(-8, 16), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
  }
  cv::putText(img, "ball speed (m/s)  vs  grasp success rate", {left, height_px - 10},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  int lx = width_px - 220;
  for (GraspPrediction p : r.config.predictions) {
    const cv::Scalar col = kModeColour[p == GraspPrediction::on ? 0 : 1];
    std::vector<cv::Point> pts;
    for (const GraspSummary& s : r.summary)
      if (s.prediction == p) pts.push_back(to_px(s.speed_mps, s.success_rate));
    for (std::size_t i = 1; i < pts.size(); ++i)
      cv::line(img, pts[i - 1], pts[i], col, 2, cv::LINE_AA);
    for (const auto& q : pts) cv::circle(img, q, 4, col, cv::FILLED, cv::LINE_AA);
    cv::putText(img, std::string("prediction ") + to_string(p), {lx, top + 30},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, col, 1, cv::LINE_AA);
    lx += 110;
  }
  return img;
}

cv::Mat grasp_track_overlay(const GraspExperimentResult& r, std::size_t index) {
  SG_EXPECTS(index < r.trials.size());
  const GraspTrialOutcome& o = r.trials[index];
  const GraspExperimentConfig& c = r.config;
  const StereoRig rig = grasp_rig();
  sim::Scene scene = grasp_scene(c);
  cv::Mat img;
  if (o.track.empty())
    return cv::Mat(rig.left.height, rig.left.width, CV_8UC3, cv::Scalar(0, 0, 0));
  const GraspFrameRecord& last = o.track.back();
  sim::NeckHeadConfig hc = c.head;
  const sim::NeckHead head(hc);
  const Eigen::Isometry3d T_world_left = head.T_base_left(last.joints);
  scene.spheres[0].center_world = last.ball_world;
  sim::RenderOptions ro = c.render;
  ro.roi.reset();
  img = sim::render_view(scene, rig.left, T_world_left, ro);
  const Eigen::Isometry3d T_left_world = T_world_left.inverse();
  auto px = [&](const Eigen::Vector3d& p_world) -> std::optional<cv::Point> {
    const auto q = rig.left.project_if_in_front(T_left_world * p_world);
    if (!q || !q->allFinite() || std::abs(q->x()) > 1e4 || std::abs(q->y()) > 1e4)
      return std::nullopt;
    return cv::Point(static_cast<int>(std::lround(q->x())), static_cast<int>(std::lround(q->y())));
  };
  auto polyline = [&](auto get, const cv::Scalar& col, int thick) {
    std::optional<cv::Point> prev;
    for (const auto& f : o.track) {
      const std::optional<Eigen::Vector3d> p = get(f);
      const auto q = p ? px(*p) : std::nullopt;
      if (q && prev) cv::line(img, *prev, *q, col, thick, cv::LINE_AA);
      prev = q;
    }
  };
  polyline([](const GraspFrameRecord& f) { return std::optional<Eigen::Vector3d>(f.ball_world); },
           cv::Scalar(40, 200, 40), 2);
  polyline([](const GraspFrameRecord& f) { return std::optional<Eigen::Vector3d>(f.hand_world); },
           cv::Scalar(220, 120, 30), 2);
  for (const auto& f : o.track) {
    if (f.ball_estimate)
      if (const auto q = px(*f.ball_estimate))
        cv::circle(img, *q, 2, cv::Scalar(30, 30, 230), cv::FILLED, cv::LINE_AA);
    if (f.arm_target)
      if (const auto q = px(*f.arm_target))
        cv::circle(img, *q, 1, cv::Scalar(0, 220, 240), cv::FILLED, cv::LINE_AA);
  }
  cv::drawMarker(img, cv::Point(static_cast<int>(rig.left.cx), static_cast<int>(rig.left.cy)),
                 cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 14, 1);
  std::ostringstream label;
  label << std::fixed << std::setprecision(1) << "trial " << o.trial << ", " << o.speed_mps
        << " m/s, prediction " << to_string(o.prediction) << ": " << to_string(o.status);
  if (o.distance_at_close_m) label << " (" << *o.distance_at_close_m * 1000 << " mm)";
  cv::putText(img, label.str(), {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255),
              2, cv::LINE_AA);
  cv::putText(img, label.str(), {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(20, 20, 20), 1,
              cv::LINE_AA);
  cv::putText(img, "green: ball (truth)  red: estimate  yellow: arm target  blue: hand",
              {10, rig.left.height - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255),
              1, cv::LINE_AA);
  return img;
}

}  // namespace stereoguide::experiments
