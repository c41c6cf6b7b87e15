#include "stereoguide/experiments/stair_approach_experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/monte_carlo.hpp"
#include "stereoguide/core/sample_statistics.hpp"
#include "stereoguide/geometry/plane_homography.hpp"
#include "stereoguide/geometry/triangulation.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/truth.hpp"
#include "stereoguide/stairs/stair_detector.hpp"

namespace stereoguide::experiments {

namespace {

using navigation::MeasurementStrategy;

double yaw_of(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d x = T.linear().col(0);
  return std::atan2(x.y(), x.x());
}

// The world of every trial: sim::default_stair_scene with the first riser's baseline midpoint at
// the world origin, facing +x; the red ball is removed (the robot would walk through it).
sim::Scene stair_world() {
  sim::Scene scene = sim::default_stair_scene(0.0, 0.0, 3);
  scene.spheres.clear();
  return scene;
}

// --- SyntheticStairSensor: a stand-in for the `stairs` pipeline without images -----------------
// True baseline end points → true cameras (real lens model) → pixels + N(0, σ²) → either
//   floor constraint: left ray ∩ the floor plane the robot believes in (METHODS A3), or
//   triangulation: linear two-view triangulation (geometry/triangulation.hpp).
// Not found when an end point is outside either image (8 px margin) or behind a camera.
class SyntheticStairSensor {
 public:
  SyntheticStairSensor(const sim::SimWalker& walker, const sim::Staircase& stair,
                       const StereoRig& rig, StairMeasurementSource source, double sigma_px,
                       std::uint64_t seed)
      : walker_(walker), rig_(rig), source_(source), sigma_px_(sigma_px), rng_(seed) {
    const sim::StairKeyPoints k = sim::stair_key_points(stair);
    ends_world_[0] = k.baseline_left_world;
    ends_world_[1] = k.baseline_right_world;
    rise_m_ = stair.rise_m;
  }

  std::optional<navigation::StairMeasurement> operator()(const navigation::FloorInCamera& floor) {
    const Eigen::Isometry3d T_left_world = walker_.T_world_camera_true().inverse();
    const Eigen::Isometry3d T_right_world = rig_.T_right_left * T_left_world;
    std::normal_distribution<double> n(0.0, sigma_px_);
    StereoRig believed = rig_;
    believed.ground = GroundPlane{floor.normal_left, floor.d_m};
    Eigen::Vector3d p_left[2];
    for (int i = 0; i < 2; ++i) {
      const auto ql = rig_.left.project_if_in_front(T_left_world * ends_world_[i]);
      const auto qr = rig_.right.project_if_in_front(T_right_world * ends_world_[i]);
      if (!ql || !qr || !rig_.left.contains(*ql, 8) || !rig_.right.contains(*qr, 8))
        return std::nullopt;
      const Eigen::Vector2d ql_noisy = *ql + Eigen::Vector2d(n(rng_), n(rng_));
      const Eigen::Vector2d qr_noisy = *qr + Eigen::Vector2d(n(rng_), n(rng_));
      if (source_ != StairMeasurementSource::triangulation) {
        const auto p = floor_point_from_left_pixel(believed, ql_noisy);
        if (!p) return std::nullopt;
        p_left[i] = *p;
      } else {
        const auto s = triangulate_linear(rig_, ql_noisy, qr_noisy);
        if (!s) return std::nullopt;
        p_left[i] = s->p_left;
      }
    }
    navigation::StairMeasurement m;
    m.endpoint_a_left = p_left[0];
    m.endpoint_b_left = p_left[1];
    m.step_height_m = rise_m_;
    return m;
  }

 private:
  const sim::SimWalker& walker_;
  StereoRig rig_;
  StairMeasurementSource source_;
  double sigma_px_;
  std::mt19937_64 rng_;
  Eigen::Vector3d ends_world_[2];
  double rise_m_ = 0;
};

struct RecordedFrame {
  cv::Mat overlay;  // left image with the detector's evidence drawn
  bool found = false;
  double distance_m = 0;  // true floor distance, camera foot point → baseline
};

// --- RenderedStairSensor: the real pipeline -----------------------------------------------------
// Ray-casts the stereo pair from the walker's TRUE (swayed) left-camera pose and runs
// stairs::detect_stairs with the ground plane the robot believes in (its head kinematics). To save
// time only the stair's neighbourhood is rendered (RenderOptions::roi: the projected bounding box
// of the staircase, grown by a margin for the floor around it); the rest stays background, which
// the detector never looks at. A partial baseline (touching the border) counts as not found: its
// end points are not the stair's, and the controller re-aims the head.
class RenderedStairSensor {
 public:
  RenderedStairSensor(const sim::SimWalker& walker, const sim::Scene& scene, const StereoRig& rig,
                      StairMeasurementSource source, const sim::RenderOptions& render,
                      std::uint64_t seed)
      : walker_(walker), scene_(scene), rig_(rig), source_(source), render_(render), rng_(seed) {
    const sim::Staircase& st = scene.stairs.front();
    const double depth = (st.steps - 1) * st.tread_m + st.top_depth_m;
    for (double x : {0.0, depth}) {
      for (double y : {-0.5 * st.width_m, 0.5 * st.width_m}) {
        for (double z : {0.0, st.steps * st.rise_m})
          corners_world_.push_back(st.T_world_stair * Eigen::Vector3d(x, y, z));
      }
    }
  }

  // Keep every view's detector overlay (for the docs' overlay strip).
  void record_into(std::vector<RecordedFrame>* frames) { frames_ = frames; }

  // Time spent so far (one trial's sensor: one thread).
  double render_seconds() const { return render_s_; }
  double detect_seconds() const { return detect_s_; }

  std::optional<navigation::StairMeasurement> operator()(const navigation::FloorInCamera& floor) {
    const Eigen::Isometry3d T_world_left = walker_.T_world_camera_true();
    sim::RenderOptions o = render_;
    o.seed = rng_();
    o.roi = roi(T_world_left);
    if (o.roi && o.roi->area() == 0) return std::nullopt;
    const auto t0 = std::chrono::steady_clock::now();
    const sim::StereoImages images = sim::render_stereo(scene_, rig_, T_world_left, o);
    const auto t1 = std::chrono::steady_clock::now();
    StereoRig believed = rig_;
    believed.ground = GroundPlane{floor.normal_left, floor.d_m};
    const stairs::StairObservation obs = stairs::detect_stairs(believed, images.left, images.right);
    render_s_ += std::chrono::duration<double>(t1 - t0).count();
    detect_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    if (frames_) {
      RecordedFrame f;
      f.overlay = stairs::draw_stair_overlay(images.left, obs);
      f.found = obs.found && !obs.partial;
      const Eigen::Vector3d cam_stair =
          scene_.stairs.front().T_world_stair.inverse() * T_world_left.translation();
      f.distance_m = -cam_stair.x();
      frames_->push_back(std::move(f));
    }
    if (!obs.found || obs.partial) return std::nullopt;
    const std::optional<stairs::StairEstimate>& e =
        source_ == StairMeasurementSource::floor_constraint ? obs.floor_constraint
        : source_ == StairMeasurementSource::triangulation
            ? obs.triangulation
            : std::optional<stairs::StairEstimate>(obs.combined);
    if (!e) return std::nullopt;
    const stairs::StairUncertainty& sigma =
        source_ == StairMeasurementSource::floor_constraint ? obs.floor_constraint_sigma
        : source_ == StairMeasurementSource::triangulation  ? obs.triangulation_sigma
                                                            : obs.uncertainty;
    navigation::StairMeasurement m;
    m.endpoint_a_left = e->endpoints_left_m[0];
    m.endpoint_b_left = e->endpoints_left_m[1];
    m.step_height_m = e->step_height_m ? e->step_height_m : obs.combined.step_height_m;
    if (sigma.distance_m > 0 && std::isfinite(sigma.distance_m))
      m.sigma_position_m = sigma.distance_m;
    return m;
  }

 private:
  // Union over both cameras of the stair's projected bounding box + margin (left image frame; the
  // right camera looks at nearly the same region, so one ROI serves both).
  std::optional<cv::Rect> roi(const Eigen::Isometry3d& T_world_left) const {
    const Eigen::Isometry3d T_left_world = T_world_left.inverse();
    const Eigen::Isometry3d T_right_world = rig_.T_right_left * T_left_world;
    double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
    for (const auto& c : corners_world_) {
      for (int cam = 0; cam < 2; ++cam) {
        const Eigen::Vector3d p = cam == 0 ? T_left_world * c : T_right_world * c;
        if (p.z() <= 0.05)
          return std::nullopt;  // part of the stair behind the camera: render it all
        const Eigen::Vector2d q =
            (cam == 0 ? rig_.left : rig_.right).without_distortion().project(p);
        u0 = std::min(u0, q.x());
        v0 = std::min(v0, q.y());
        u1 = std::max(u1, q.x());
        v1 = std::max(v1, q.y());
      }
    }
    const double margin = 0.15 * std::max(u1 - u0, v1 - v0) + 40;
    const cv::Rect image(0, 0, rig_.left.width, rig_.left.height);
    const cv::Rect r(static_cast<int>(std::floor(u0 - margin)),
                     static_cast<int>(std::floor(v0 - margin)),
                     static_cast<int>(std::ceil(u1 - u0 + 2 * margin)),
                     static_cast<int>(std::ceil(v1 - v0 + 2 * margin)));
    return r & image;
  }

  const sim::SimWalker& walker_;
  const sim::Scene& scene_;
  StereoRig rig_;
  StairMeasurementSource source_;
  sim::RenderOptions render_;
  std::mt19937_64 rng_;
  std::vector<Eigen::Vector3d> corners_world_;
  double render_s_ = 0, detect_s_ = 0;
  std::vector<RecordedFrame>* frames_ = nullptr;
};

}  // namespace

const char* to_string(StairPerception p) {
  return p == StairPerception::synthetic ? "synthetic" : "rendered";
}
const char* to_string(StairMeasurementSource s) {
  switch (s) {
    case StairMeasurementSource::floor_constraint:
      return "floor_constraint";
    case StairMeasurementSource::triangulation:
      return "triangulation";
    case StairMeasurementSource::combined:
      return "combined";
  }
  return "?";
}
std::optional<StairPerception> stair_perception_from_string(const std::string& name) {
  if (name == "synthetic") return StairPerception::synthetic;
  if (name == "rendered") return StairPerception::rendered;
  return std::nullopt;
}
std::optional<StairMeasurementSource> stair_source_from_string(const std::string& name) {
  if (name == "floor_constraint" || name == "floor")
    return StairMeasurementSource::floor_constraint;
  if (name == "triangulation") return StairMeasurementSource::triangulation;
  if (name == "combined") return StairMeasurementSource::combined;
  return std::nullopt;
}

bool rendered_stair_perception_available() { return true; }

namespace {
StairTrialOutcome run_trial(const StairApproachExperimentConfig& cfg, int trial,
                            MeasurementStrategy strategy, std::vector<RecordedFrame>* frames);
}  // namespace

StairTrialOutcome run_stair_approach_trial(const StairApproachExperimentConfig& cfg, int trial,
                                           MeasurementStrategy strategy) {
  return run_trial(cfg, trial, strategy, nullptr);
}

namespace {
StairTrialOutcome run_trial(const StairApproachExperimentConfig& cfg, int trial,
                            MeasurementStrategy strategy, std::vector<RecordedFrame>* frames) {
  // Everything random about the trial comes from (seed, trial), independent of the strategy.
  std::mt19937_64 rng(trial_seed(cfg.seed, static_cast<std::uint64_t>(trial)));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double distance_m =
      cfg.min_start_distance_m +
      0.5 * (u(rng) + 1) * (cfg.max_start_distance_m - cfg.min_start_distance_m);
  const double bearing = u(rng) * cfg.max_start_bearing_deg * kDeg;
  const double yaw_offset = u(rng) * cfg.max_start_yaw_deg * kDeg;
  const double scale = 1.0 + u(rng) * cfg.forward_scale_spread;
  const double turn_bias = u(rng) * cfg.turn_bias_spread_deg * kDeg;
  const std::uint64_t walker_seed = rng(), sensor_seed = rng();

  const sim::Scene scene = stair_world();
  const sim::Staircase& stair = scene.stairs.front();
  const StereoRig rig = sim::humanoid_head_rig();

  // Start: `distance_m` from the baseline midpoint, `bearing` off the stair's normal (on the
  // approach side), heading `yaw_offset` away from facing the midpoint.
  const Eigen::Vector3d mid = stair.T_world_stair.translation();
  const double stair_yaw = yaw_of(stair.T_world_stair);
  const Eigen::Vector3d p_start =
      mid -
      distance_m * Eigen::Vector3d(std::cos(stair_yaw + bearing), std::sin(stair_yaw + bearing), 0);
  sim::SimWalkerConfig wc = cfg.walker;
  wc.camera_left_m = 0.5 * rig.baseline_m();
  wc.T_world_body_start = Eigen::Isometry3d::Identity();
  wc.T_world_body_start.translation() = Eigen::Vector3d(p_start.x(), p_start.y(), 0);
  const double start_yaw = stair_yaw + bearing + yaw_offset;
  wc.T_world_body_start.linear() =
      Eigen::AngleAxisd(start_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  wc.error.forward_scale = scale;
  wc.error.turn_bias_rad = turn_bias;
  wc.seed = walker_seed;
  sim::SimWalker walker(wc);

  navigation::StairSensor sensor;
  std::optional<SyntheticStairSensor> synthetic;
  std::optional<RenderedStairSensor> rendered;
  if (cfg.perception == StairPerception::synthetic) {
    synthetic.emplace(walker, stair, rig, cfg.source, cfg.pixel_sigma_px, sensor_seed);
    sensor = [&](const navigation::FloorInCamera& f) { return (*synthetic)(f); };
  } else {
    rendered.emplace(walker, scene, rig, cfg.source, cfg.render, sensor_seed);
    rendered->record_into(frames);
    sensor = [&](const navigation::FloorInCamera& f) { return (*rendered)(f); };
  }

  navigation::StairApproachConfig cc = cfg.controller;
  cc.strategy = strategy;
  const navigation::StairApproachResult r = navigation::approach_stair(walker, sensor, cc);

  StairTrialOutcome o;
  o.trial = trial;
  o.strategy = strategy;
  o.start_distance_m = distance_m;
  o.start_yaw_deg = yaw_offset / kDeg;
  o.status = r.status;
  o.detail = r.detail;
  o.steps = r.steps;
  o.measurements = r.measurements;
  o.sensor_calls = r.sensor_calls;
  o.gated = r.gated;
  // Truth where the robot stopped (before the step-up if it stepped up).
  const Eigen::Isometry3d T_world_body =
      walker.stepped_up() ? walker.T_world_body_before_step_up() : walker.T_world_body_true();
  const Eigen::Vector3d toe_stair =
      stair.T_world_stair.inverse() *
      (T_world_body * Eigen::Vector3d(walker.geometry().toe_forward_m, 0, 0));
  o.clearance_error_m = -toe_stair.x() - cc.target_clearance_m;
  o.yaw_error_deg = navigation::wrap_angle_rad(yaw_of(T_world_body) - stair_yaw) / kDeg;
  o.lateral_offset_m = toe_stair.y();
  // Error budget of the closed-loop finish: how wrong the estimate was at the last look (believed
  // minus true distance from the body to the baseline line), and how far the blind steps missed
  // the planned distance (walking noise + gait-calibration error).
  o.blind_steps = r.blind_steps;
  o.blind_distance_m = r.blind_distance_m;
  if (r.last_look_body && walker.stepped_up()) {
    const auto& executed = walker.executed_steps();
    const std::size_t first_blind = executed.size() - static_cast<std::size_t>(r.blind_steps);
    Eigen::Isometry3d T_world_look = walker.T_world_body_before_step_up();
    double walked_m = 0;
    for (std::size_t i = executed.size(); i-- > first_blind;) {
      T_world_look = T_world_look * robot::step_transform(executed[i]).inverse();
      walked_m += executed[i].forward_m;
    }
    const Eigen::Vector3d n_world = stair.T_world_stair.linear().col(0);
    const double true_line_m =
        (stair.T_world_stair.translation() - T_world_look.translation()).dot(n_world);
    o.last_look_error_m = r.last_look_body->mid_m.dot(r.last_look_body->normal()) - true_line_m;
    o.blind_walk_error_m = walked_m - r.blind_distance_m;
  }
  o.forward_scale_true = wc.error.forward_scale;
  o.forward_scale_estimated = r.gait.forward_scale;
  o.turn_bias_true_deg = wc.error.turn_bias_rad / kDeg;
  o.turn_bias_estimated_deg = r.gait.turn_bias_rad / kDeg;
  if (rendered) {
    o.render_seconds = rendered->render_seconds();
    o.detect_seconds = rendered->detect_seconds();
  }
  o.success = r.status == navigation::ApproachStatus::stepped_up &&
              std::abs(o.clearance_error_m) <= cfg.success_clearance_m &&
              std::abs(o.yaw_error_deg) <= cfg.success_yaw_deg;
  // Paths: truth from the executed steps; odometry anchored at the true start.
  Eigen::Isometry3d T_true = wc.T_world_body_start, T_odom = wc.T_world_body_start;
  o.true_path_world.push_back(T_true.translation().head<2>());
  o.odom_path_world.push_back(T_odom.translation().head<2>());
  std::size_t executed = 0;
  for (const navigation::ApproachLogEntry& e : r.log) {
    if (e.command.forward_m == 0 && e.command.lateral_m == 0 && e.command.turn_rad == 0) continue;
    if (executed >= walker.executed_steps().size()) break;
    T_true = T_true * robot::step_transform(walker.executed_steps()[executed++]);
    T_odom = T_odom * robot::step_transform(e.command);
    o.true_path_world.push_back(T_true.translation().head<2>());
    o.odom_path_world.push_back(T_odom.translation().head<2>());
  }
  return o;
}

}  // namespace

cv::Mat overlay_strip(const StairApproachExperimentConfig& config, int trial,
                      MeasurementStrategy strategy, int frames, int frame_width_px) {
  SG_EXPECTS(frames >= 1 && frame_width_px >= 80);
  if (config.perception != StairPerception::rendered) return {};
  std::vector<RecordedFrame> recorded;
  run_trial(config, trial, strategy, &recorded);
  std::vector<const RecordedFrame*> found;
  for (const RecordedFrame& f : recorded) {
    if (f.found) found.push_back(&f);
  }
  if (found.empty()) return {};
  // Evenly spaced over the approach, always including the first and the last look.
  std::vector<cv::Mat> tiles;
  const int n = std::min<int>(frames, static_cast<int>(found.size()));
  for (int i = 0; i < n; ++i) {
    const std::size_t k =
        n == 1 ? found.size() - 1 : (found.size() - 1) * static_cast<std::size_t>(i) / (n - 1);
    cv::Mat tile;
    const cv::Mat& src = found[k]->overlay;
    cv::resize(src, tile, {frame_width_px, frame_width_px * src.rows / src.cols}, 0, 0,
               cv::INTER_AREA);
    std::ostringstream label;
    label << std::fixed << std::setprecision(2) << found[k]->distance_m << " m";
    const cv::Point at(6, tile.rows - 8);  // bottom left: the overlay writes its numbers at the top
    cv::putText(tile, label.str(), at, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 3,
                cv::LINE_AA);
    cv::putText(tile, label.str(), at, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    tiles.push_back(tile);
  }
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  return strip;
}

StairStrategySummary summarize(const std::vector<StairTrialOutcome>& outcomes) {
  StairStrategySummary s;
  s.trials = static_cast<int>(outcomes.size());
  if (outcomes.empty()) return s;
  std::vector<double> clearance, yaw, look, walk;
  int ok = 0;
  double steps = 0, meas = 0;
  for (const StairTrialOutcome& o : outcomes) {
    ok += o.success;
    clearance.push_back(std::abs(o.clearance_error_m));
    yaw.push_back(std::abs(o.yaw_error_deg));
    if (o.last_look_error_m) look.push_back(std::abs(*o.last_look_error_m));
    if (o.blind_walk_error_m) walk.push_back(std::abs(*o.blind_walk_error_m));
    steps += o.steps;
    meas += o.measurements;
    s.render_seconds += o.render_seconds;
    s.detect_seconds += o.detect_seconds;
    s.sensor_calls += o.sensor_calls;
    ++s.status_counts[navigation::to_string(o.status)];
  }
  s.p95_last_look_error_m = percentile(look, 0.95);
  s.p95_blind_walk_error_m = percentile(walk, 0.95);
  const double n = static_cast<double>(outcomes.size());
  s.success_rate = ok / n;
  s.median_clearance_error_m = percentile(clearance, 0.5).value_or(0);
  s.p95_clearance_error_m = percentile(clearance, 0.95).value_or(0);
  s.p95_yaw_error_deg = percentile(yaw, 0.95).value_or(0);
  s.mean_steps = steps / n;
  s.mean_measurements = meas / n;
  return s;
}

StairApproachExperimentResult run_stair_approach_experiment(
    const StairApproachExperimentConfig& cfg) {
  SG_EXPECTS(cfg.trials >= 0 && !cfg.strategies.empty());
  if (cfg.perception == StairPerception::rendered && !rendered_stair_perception_available()) {
    throw Error(
        "rendered stair perception needs the `stairs` pipeline, which is not built in; "
        "use "
        "--perception synthetic",
        "--perception");
  }
  const auto t0 = std::chrono::steady_clock::now();
  StairApproachExperimentResult result;
  result.config = cfg;
  result.config.progress = nullptr;  // the listener need not outlive the run
  const std::size_t per_trial = cfg.strategies.size();
  const std::size_t jobs = static_cast<std::size_t>(cfg.trials) * per_trial;
  // One job per (trial, strategy); every strategy of a trial sees the same random start, drawn
  // from trial_seed(seed, trial) inside the trial.
  result.trials = run_trials(static_cast<int>(jobs), cfg.threads, cfg.seed,
                             [&](const Trial& job) {
                               const auto j = static_cast<std::size_t>(job.index);
                               return run_stair_approach_trial(cfg, static_cast<int>(j / per_trial),
                                                               cfg.strategies[j % per_trial]);
                             },
                             {.progress = cfg.progress, .stop = {}})
                      .value();
  for (MeasurementStrategy s : cfg.strategies) {
    std::vector<StairTrialOutcome> of;
    for (const auto& o : result.trials) {
      if (o.strategy == s) of.push_back(o);
    }
    result.summary[navigation::to_string(s)] = summarize(of);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

namespace {
nlohmann::json json_or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json to_json(const StairApproachExperimentResult& r) {
  nlohmann::json trials = nlohmann::json::array();
  for (const StairTrialOutcome& o : r.trials) {
    trials.push_back({{"trial", o.trial},
                      {"strategy", navigation::to_string(o.strategy)},
                      {"start_distance_m", o.start_distance_m},
                      {"start_yaw_deg", o.start_yaw_deg},
                      {"status", navigation::to_string(o.status)},
                      {"clearance_error_m", o.clearance_error_m},
                      {"yaw_error_deg", o.yaw_error_deg},
                      {"lateral_offset_m", o.lateral_offset_m},
                      {"steps", o.steps},
                      {"measurements", o.measurements},
                      {"sensor_calls", o.sensor_calls},
                      {"gated", o.gated},
                      {"success", o.success},
                      {"blind_steps", o.blind_steps},
                      {"blind_distance_m", o.blind_distance_m},
                      {"forward_scale_true", o.forward_scale_true},
                      {"forward_scale_estimated", o.forward_scale_estimated},
                      {"turn_bias_true_deg", o.turn_bias_true_deg},
                      {"turn_bias_estimated_deg", o.turn_bias_estimated_deg}});
    if (o.last_look_error_m) trials.back()["last_look_error_m"] = *o.last_look_error_m;
    if (o.blind_walk_error_m) trials.back()["blind_walk_error_m"] = *o.blind_walk_error_m;
    if (r.config.perception == StairPerception::rendered) {
      trials.back()["render_s"] = o.render_seconds;
      trials.back()["detect_s"] = o.detect_seconds;
    }
    if (!o.detail.empty()) trials.back()["detail"] = o.detail;
  }
  nlohmann::json summary = nlohmann::json::object();
  for (const auto& [name, s] : r.summary) {
    summary[name] = {{"trials", s.trials},
                     {"success_rate", s.success_rate},
                     {"median_clearance_error_m", s.median_clearance_error_m},
                     {"p95_clearance_error_m", s.p95_clearance_error_m},
                     {"p95_yaw_error_deg", s.p95_yaw_error_deg},
                     {"mean_steps", s.mean_steps},
                     {"mean_measurements", s.mean_measurements},
                     {"p95_last_look_error_m", json_or_null(s.p95_last_look_error_m)},
                     {"p95_blind_walk_error_m", json_or_null(s.p95_blind_walk_error_m)},
                     {"sensor_calls", s.sensor_calls},
                     {"render_s", s.render_seconds},
                     {"detect_s", s.detect_seconds},
                     {"status_counts", s.status_counts}};
  }
  const StairApproachExperimentConfig& c = r.config;
  nlohmann::json config = {{"trials", c.trials},
                           {"seed", c.seed},
                           {"perception", to_string(c.perception)},
                           {"source", to_string(c.source)},
                           {"stage_steps", c.controller.stage_steps},
                           {"filter", navigation::filter_name(c.controller.averaging.rule)},
                           {"fixed_fraction", c.controller.averaging.fixed_fraction},
                           {"target_clearance_m", c.controller.target_clearance_m},
                           {"success_clearance_m", c.success_clearance_m},
                           {"success_yaw_deg", c.success_yaw_deg},
                           {"start_distance_m", {c.min_start_distance_m, c.max_start_distance_m}},
                           {"max_start_yaw_deg", c.max_start_yaw_deg},
                           {"forward_scale_spread", c.forward_scale_spread},
                           {"turn_bias_spread_deg", c.turn_bias_spread_deg},
                           {"min_measure_distance_m", c.controller.min_measure_distance_m},
                           {"last_look_measurements", c.controller.last_look_measurements},
                           {"calibrate_gait", c.controller.calibrate_gait},
                           {"threads", c.threads}};
  if (c.perception == StairPerception::rendered) {
    config["render"] = {{"supersample", c.render.supersample},
                        {"noise_sigma", c.render.noise_sigma},
                        {"blur_sigma_px", c.render.blur_sigma_px}};
  }
  return {{"trials", trials}, {"summary", summary}, {"config", config}, {"seconds", r.seconds}};
}

std::string to_markdown(const StairApproachExperimentResult& r, const std::string& command) {
  std::ostringstream md;
  md << std::fixed;
  const StairApproachExperimentConfig& c = r.config;
  md << "Humanoid stair approach (docs/methods.md A5–A6): " << c.trials << " trials, seed "
     << c.seed << ", perception `" << to_string(c.perception) << "`"
     << (c.perception == StairPerception::synthetic
             ? " (SyntheticStairSensor: true end points through the lens "
               "model + pixel noise, no rendering)"
             : " (ray-cast stereo images → `stairs` pipeline)")
     << ", source `" << to_string(c.source) << "`, filter `"
     << navigation::filter_name(c.controller.averaging.rule)
     << "`, staged K = " << c.controller.stage_steps << ". Starts " << std::setprecision(0)
     << c.min_start_distance_m << "–" << c.max_start_distance_m << " m from the stair, ±"
     << c.max_start_yaw_deg << "° yaw; walker forward scale 1 ± " << std::setprecision(2)
     << c.forward_scale_spread << ", turn bias ± " << c.turn_bias_spread_deg
     << "°/step, head sway σ " << c.walker.sway.rotation_sigma_rad / kDeg
     << "°. Success: stepped up with |toe clearance − " << std::setprecision(0)
     << c.controller.target_clearance_m * 100 << " cm| ≤ " << std::setprecision(1)
     << c.success_clearance_m * 100 << " cm and |yaw| ≤ " << c.success_yaw_deg << "°. Run time "
     << std::setprecision(1) << r.seconds << " s.\n\n";
  md << "    " << command << "\n\n";
  if (c.perception == StairPerception::rendered) {
    md << "Rendering: " << c.render.supersample << "×" << c.render.supersample
       << " samples per pixel (chosen for speed), " << std::setprecision(1) << "noise σ "
       << c.render.noise_sigma << " grey levels, blur σ " << c.render.blur_sigma_px
       << " px, only the stair's neighbourhood rendered. ";
    double render_s = 0, detect_s = 0;
    int calls = 0;
    for (const auto& [name, x] : r.summary) {
      render_s += x.render_seconds;
      detect_s += x.detect_seconds;
      calls += x.sensor_calls;
    }
    md << "Sensor time summed over threads: render " << render_s << " s, detect " << detect_s
       << " s for " << calls << " sensor calls (" << std::setprecision(0)
       << 1000 * render_s / std::max(1, calls) << " + " << 1000 * detect_s / std::max(1, calls)
       << " ms per call).\n\n";
  }
  md << "Closed loop: the last look is taken with the camera " << std::setprecision(2)
     << c.controller.min_measure_distance_m << " m from the baseline ("
     << c.controller.last_look_measurements
     << " measurements standing), the rest walked blind with the learnt gait correction"
     << (c.controller.calibrate_gait ? "" : " (off)") << "; see docs/navigation.md.\n\n";
  md << "| strategy | success | median \\|clearance err\\| (cm) | p95 (cm) | p95 \\|yaw err\\| (°) "
        "| mean steps | mean "
        "measurements | p95 \\|last-look err\\| (cm) | p95 \\|blind-walk err\\| (cm) "
        "|\n|---|---|---|---|---|---|---|---|---|\n";
  for (MeasurementStrategy s : c.strategies) {
    const auto it = r.summary.find(navigation::to_string(s));
    if (it == r.summary.end()) continue;
    const StairStrategySummary& x = it->second;
    md << "| " << it->first << " | " << std::setprecision(0) << x.success_rate * 100 << " % | "
       << std::setprecision(2) << x.median_clearance_error_m * 100 << " | "
       << x.p95_clearance_error_m * 100 << " | " << x.p95_yaw_error_deg << " | "
       << std::setprecision(1) << x.mean_steps << " | " << x.mean_measurements << " | ";
    if (it->first == "open_loop") {
      md << "– | – |\n";
    } else {
      auto cm_or_dash = [](const std::optional<double>& v) {
        std::ostringstream o;
        if (v) {
          o << std::fixed << std::setprecision(2) << *v * 100;
        } else {
          o << "–";
        }
        return o.str();
      };
      md << cm_or_dash(x.p95_last_look_error_m) << " | " << cm_or_dash(x.p95_blind_walk_error_m)
         << " |\n";
    }
  }
  // Final error by start distance (1 m bins): mean |clearance error| per strategy.
  md << "\nMean |clearance error| (cm) by start distance:\n\n| start distance |";
  for (MeasurementStrategy s : c.strategies) md << " " << navigation::to_string(s) << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < c.strategies.size(); ++i) md << "---|";
  md << "\n";
  for (double lo = std::floor(c.min_start_distance_m); lo < c.max_start_distance_m; lo += 1.0) {
    md << "| " << std::setprecision(0) << lo << "–" << lo + 1 << " m |";
    for (MeasurementStrategy s : c.strategies) {
      double sum = 0;
      int n = 0;
      for (const auto& o : r.trials) {
        if (o.strategy == s && o.start_distance_m >= lo && o.start_distance_m < lo + 1) {
          sum += std::abs(o.clearance_error_m);
          ++n;
        }
      }
      if (n == 0) {
        md << " – |";
      } else {
        md << " " << std::setprecision(2) << 100 * sum / n << " (n=" << n << ") |";
      }
    }
    md << "\n";
  }
  const auto open = r.summary.find("open_loop"), staged = r.summary.find("staged");
  if (open != r.summary.end() && staged != r.summary.end() &&
      staged->second.median_clearance_error_m > 0) {
    md << "\nOpen loop vs staged: median error " << std::setprecision(1)
       << open->second.median_clearance_error_m / staged->second.median_clearance_error_m
       << "× larger, success " << std::setprecision(0) << open->second.success_rate * 100
       << " % vs " << staged->second.success_rate * 100 << " %.\n";
  }
  return md.str();
}

namespace {
const cv::Scalar kStrategyColour[3] = {{40, 40, 220}, {40, 170, 40}, {200, 120, 30}};  // BGR
cv::Scalar colour_of(MeasurementStrategy s) { return kStrategyColour[static_cast<int>(s)]; }
}  // namespace

cv::Mat top_down_picture(const StairApproachExperimentResult& r, int trial, int size_px) {
  cv::Mat img(size_px, size_px, CV_8UC3, cv::Scalar(250, 250, 250));
  std::vector<const StairTrialOutcome*> runs;
  for (const auto& o : r.trials) {
    if (o.trial == trial) runs.push_back(&o);
  }
  if (runs.empty()) return img;
  // World window: the stair and every path, with a margin; x up in the picture, y to the left.
  Eigen::Vector2d lo(-0.3, -0.6), hi(0.9, 0.6);
  for (const auto* o : runs) {
    for (const auto& p : o->true_path_world) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const double span = std::max(hi.x() - lo.x(), hi.y() - lo.y()) + 0.6;
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  const double px_per_m = size_px / span;
  auto to_px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(size_px / 2 - (p.y() - centre.y()) * px_per_m)),
                     static_cast<int>(std::lround(size_px / 2 - (p.x() - centre.x()) * px_per_m)));
  };
  const sim::Staircase stair = stair_world().stairs.front();
  for (int i = 0; i < stair.steps; ++i) {
    const double x0 = i * stair.tread_m,
                 x1 = (i + 1 == stair.steps) ? x0 + stair.top_depth_m : x0 + stair.tread_m;
    std::vector<cv::Point> poly;
    for (const Eigen::Vector3d& c :
         {Eigen::Vector3d(x0, -stair.width_m / 2, 0), Eigen::Vector3d(x1, -stair.width_m / 2, 0),
          Eigen::Vector3d(x1, stair.width_m / 2, 0), Eigen::Vector3d(x0, stair.width_m / 2, 0)}) {
      poly.push_back(to_px((stair.T_world_stair * c).head<2>()));
    }
    cv::fillConvexPoly(img, poly, cv::Scalar(90, 190 - 30 * i, 90), cv::LINE_AA);
    cv::polylines(img, poly, true, cv::Scalar(30, 90, 30), 1, cv::LINE_AA);
  }
  int legend_y = 20;
  for (const auto* o : runs) {
    const cv::Scalar col = colour_of(o->strategy);
    for (std::size_t i = 1; i < o->odom_path_world.size(); ++i) {
      cv::line(img, to_px(o->odom_path_world[i - 1]), to_px(o->odom_path_world[i]),
               col * 0.5 + cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
    }
    for (std::size_t i = 1; i < o->true_path_world.size(); ++i) {
      cv::line(img, to_px(o->true_path_world[i - 1]), to_px(o->true_path_world[i]), col, 2,
               cv::LINE_AA);
    }
    for (const auto& p : o->true_path_world)
      cv::circle(img, to_px(p), 2, col, cv::FILLED, cv::LINE_AA);
    std::ostringstream label;
    label << navigation::to_string(o->strategy) << ": " << std::fixed << std::setprecision(1)
          << o->clearance_error_m * 100 << " cm, " << o->yaw_error_deg << " deg"
          << (o->success ? "" : " (fail)");
    cv::putText(img, label.str(), {10, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.5, col, 1,
                cv::LINE_AA);
    legend_y += 20;
  }
  cv::putText(img, "thick: true path, thin: odometry; stair green; x up", {10, size_px - 12},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  return img;
}

cv::Mat error_vs_distance_plot(const StairApproachExperimentResult& r, int width_px,
                               int height_px) {
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 60, right = 20, top = 20, bottom = 45;
  double max_err_cm = 3.0;
  for (const auto& o : r.trials)
    max_err_cm = std::max(max_err_cm, std::abs(o.clearance_error_m) * 100);
  max_err_cm = std::min(max_err_cm, 50.0);
  const double x0 = r.config.min_start_distance_m, x1 = r.config.max_start_distance_m;
  auto to_px = [&](double d, double e_cm) {
    const double fx = (d - x0) / std::max(1e-9, x1 - x0),
                 fy = std::min(e_cm, max_err_cm) / max_err_cm;
    return cv::Point(left + static_cast<int>(fx * (width_px - left - right)),
                     height_px - bottom - static_cast<int>(fy * (height_px - top - bottom)));
  };
  cv::rectangle(img, to_px(x0, max_err_cm), to_px(x1, 0), cv::Scalar(0, 0, 0), 1);
  const double tol_cm = r.config.success_clearance_m * 100;
  cv::line(img, to_px(x0, tol_cm), to_px(x1, tol_cm), cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  cv::putText(img, "1.5 cm", to_px(x0, tol_cm) + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(120, 120, 120));
  for (const auto& o : r.trials) {
    cv::circle(img, to_px(o.start_distance_m, std::abs(o.clearance_error_m) * 100), 3,
               colour_of(o.strategy), o.success ? cv::FILLED : 1, cv::LINE_AA);
  }
  std::ostringstream ymax;
  ymax << std::fixed << std::setprecision(1) << max_err_cm << " cm";
  cv::putText(img, ymax.str(), {4, top + 10}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  cv::putText(img, "0", {left - 14, height_px - bottom + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(0, 0, 0));
  std::ostringstream xl;
  xl << std::fixed << std::setprecision(0) << "start distance " << x0 << " .. " << x1
     << " m;  |final clearance error|";
  cv::putText(img, xl.str(), {left, height_px - 25}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0));
  int lx = left;
  for (MeasurementStrategy s : r.config.strategies) {
    cv::putText(img, navigation::to_string(s), {lx, height_px - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                colour_of(s), 1, cv::LINE_AA);
    lx += 110;
  }
  return img;
}

}  // namespace stereoguide::experiments
