#include "stereoguide/experiments/handeye_experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <thread>

#include <Eigen/LU>

#include "stereoguide/handeye/plate_corner_tracker.hpp"
#include "stereoguide/sim/active_head.hpp"
#include "stereoguide/sim/cartesian_arm.hpp"

namespace stereoguide::experiments {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
using robot::HeadCamera;

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Corner ids: reference plate 0 BL (= F), 3 TL; target plate 12 TR (= T), 11 BR.
constexpr int kF = 0, kRefTL = 3, kT = 12, kTgtBR = 11;

Eigen::Vector3d plate_corner(const sim::Plate& p, int corner) {
  const double x = (corner == 1 || corner == 2) ? p.width_m : 0.0;
  const double y = (corner == 2 || corner == 3) ? p.height_m : 0.0;
  return p.T_world_plate * Eigen::Vector3d(x, y, 0);
}

struct World {
  sim::Scene base;           // without the reference plate
  sim::Plate reference;      // pose relative to the arm point: T_world_plate = translate(F) · R
  Eigen::Matrix3d R_world_ref;
  sim::Plate target;
  Eigen::Vector3d T_world;   // target corner
  Eigen::Vector3d F_start;
  Eigen::Isometry3d T_world_head;
  Eigen::Vector3d fixation_world;
};

sim::Plate reference_at(const World& w, const Eigen::Vector3d& F) {
  sim::Plate p = w.reference;
  p.T_world_plate = Eigen::Isometry3d::Identity();
  p.T_world_plate.linear() = w.R_world_ref;
  p.T_world_plate.translation() = F;
  return p;
}

// Plate facing the head (plate z toward the head), x to the head's right, yawed by yaw_rad.
Eigen::Matrix3d plate_rotation(const Eigen::Isometry3d& T_world_head, double yaw_rad) {
  Eigen::Matrix3d R_head_plate;
  R_head_plate.col(0) = Eigen::Vector3d(0, -1, 0);
  R_head_plate.col(1) = Eigen::Vector3d(0, 0, 1);
  R_head_plate.col(2) = Eigen::Vector3d(-1, 0, 0);
  return T_world_head.linear() * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_head_plate;
}

// Head frame (x fwd, y left, z up) → report axes X right, Y up, Z depth.
Eigen::Vector3d to_report(const Eigen::Vector3d& v_head) { return {-v_head.y(), v_head.z(), v_head.x()}; }

World make_world(const HandeyeExperimentConfig& cfg, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  World w;
  const Eigen::Vector3d c_ws(0.6, 0.0, 0.25);
  const double yaw = 25 * kDeg * U(rng);
  const double D = cfg.depth_m - 0.05;
  const Eigen::Vector3d dir(std::cos(yaw), std::sin(yaw), 0);
  w.T_world_head = Eigen::Isometry3d::Identity();
  w.T_world_head.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  w.T_world_head.translation() = c_ws - D * dir + Eigen::Vector3d(0, 0, 0.25);
  w.fixation_world = c_ws;
  const Eigen::Matrix3d R = w.T_world_head.linear();
  // Target corner within the static view at every focal length: depth ∈ [depth − 0.1, depth].
  const Eigen::Vector3d t_off_head(0.05 * U(rng), 0.05 * U(rng), 0.04 * U(rng));
  w.T_world = c_ws + R * t_off_head;
  w.target.width_m = 0.090;
  w.target.height_m = 0.094;
  w.target.thickness_m = cfg.plate_thickness_m;
  w.target.corner_radius_m = cfg.plate_corner_radius_m;
  w.target.material.albedo_rgb = {0.10, 0.10, 0.12};
  w.reference = w.target;
  w.reference.material.albedo_rgb = {0.14, 0.12, 0.10};
  const Eigen::Matrix3d R_tgt = plate_rotation(w.T_world_head, cfg.max_plate_yaw_deg * kDeg * U(rng));
  w.target.T_world_plate = Eigen::Isometry3d::Identity();
  w.target.T_world_plate.linear() = R_tgt;
  w.target.T_world_plate.translation() = w.T_world - R_tgt * Eigen::Vector3d(w.target.width_m, w.target.height_m, 0);
  w.R_world_ref = plate_rotation(w.T_world_head, cfg.max_plate_yaw_deg * kDeg * U(rng));
  // Start: above the target (paper: the reference approaches with a vertical offset), anywhere around.
  const Eigen::Vector3d f_off_head(0.12 * U(rng), 0.12 * U(rng), 0.10 + 0.05 * U(rng));
  w.F_start = w.T_world + R * f_off_head;
  w.base.floor.enabled = false;
  w.base.background_rgb = {0.72, 0.72, 0.70};
  w.base.plates.push_back(w.target);
  return w;
}

sim::ActiveHeadConfig make_head_config(const HandeyeExperimentConfig& cfg, const World& w, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  sim::ActiveHeadConfig h;
  h.T_world_head = w.T_world_head;
  h.baseline_m = cfg.baseline_m;
  h.initial_focal_mm = cfg.start_focal_mm;
  h.cyclotorsion_rad = 0.5 * kDeg * U(rng);
  h.tilt_difference_rad = 0.3 * kDeg * U(rng);
  h.vertical_offset_m = 0.003 * U(rng);
  h.focal_scale_error_left = 0.005 * U(rng);
  h.focal_scale_error_right = 0.005 * U(rng);
  h.focal_zoom_error = 0.01 * U(rng);
  h.principal_offset_px = Eigen::Vector2d(5 * U(rng), 5 * U(rng));
  h.principal_drift_px_per_mm = Eigen::Vector2d(0.1 * U(rng), 0.1 * U(rng));
  h.seed = rng();
  return h;
}

// True projections + Gaussian noise (CornerMode::analytic).
class AnalyticCorners final : public handeye::StereoCornerSource {
 public:
  AnalyticCorners(const sim::ActiveHead& head, std::function<std::vector<std::pair<int, Eigen::Vector3d>>()> points,
                  double sigma_px, std::uint64_t seed)
      : head_(head), points_(std::move(points)), sigma_(sigma_px), rng_(seed) {}
  handeye::MeasurementOutcome measure() override {
    std::normal_distribution<double> n(0.0, sigma_);
    handeye::MeasurementOutcome out;
    handeye::StereoMeasurement m;
    bool ok_l = true, ok_r = true;
    for (const auto& [id, p] : points_()) {
      const auto ql = head_.project(HeadCamera::left, p);
      const auto qr = head_.project(HeadCamera::right, p);
      const bool in_l = ql && head_.camera(HeadCamera::left).contains(*ql, 3);
      const bool in_r = qr && head_.camera(HeadCamera::right).contains(*qr, 3);
      if (id == kF || id == kT) {
        ok_l &= in_l;
        ok_r &= in_r;
      }
      if (!in_l || !in_r) continue;
      const handeye::StereoPixel sp{*ql + Eigen::Vector2d(n(rng_), n(rng_)), *qr + Eigen::Vector2d(n(rng_), n(rng_))};
      if (id == kF) {
        m.reference = sp;
      } else if (id == kT) {
        m.target = sp;
      } else {
        m.auxiliary.push_back(sp);
        m.auxiliary_ids.push_back(id);
        m.auxiliary_moving.push_back(id < 10 ? 1 : 0);
      }
    }
    if (!ok_l || !ok_r) {
      out.failure = !ok_l && !ok_r ? handeye::MeasurementFailure::lost_in_both
                                   : (!ok_l ? handeye::MeasurementFailure::lost_in_left
                                            : handeye::MeasurementFailure::lost_in_right);
      out.detail = handeye::to_string(*out.failure);
      return out;
    }
    out.value = std::move(m);
    return out;
  }

 private:
  const sim::ActiveHead& head_;
  std::function<std::vector<std::pair<int, Eigen::Vector3d>>()> points_;
  double sigma_;
  std::mt19937_64 rng_;
};

// Forwards to a source and records its F/T errors against the true projections.
class AuditedCorners final : public handeye::StereoCornerSource {
 public:
  AuditedCorners(handeye::StereoCornerSource& inner, const sim::ActiveHead& head,
                 std::function<Eigen::Vector3d()> F_true, Eigen::Vector3d T_true)
      : inner_(inner), head_(head), F_true_(std::move(F_true)), T_true_(std::move(T_true)) {}
  handeye::MeasurementOutcome measure() override {
    handeye::MeasurementOutcome o = inner_.measure();
    if (o) {
      add(o.value->reference, F_true_());
      add(o.value->target, T_true_);
    }
    return o;
  }
  void expect_motion(handeye::PointGroup g, const handeye::ImageMotion& l, const handeye::ImageMotion& r) override {
    inner_.expect_motion(g, l, r);
  }
  double sum = 0, sum2 = 0;
  int n = 0;

 private:
  void add(const handeye::StereoPixel& q, const Eigen::Vector3d& p) {
    const auto ql = head_.project(HeadCamera::left, p);
    const auto qr = head_.project(HeadCamera::right, p);
    if (!ql || !qr) return;
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(q.left_px - *ql), Eigen::Vector2d(q.right_px - *qr)}) {
      for (int k = 0; k < 2; ++k) {
        sum += d[k];
        sum2 += d[k] * d[k];
        ++n;
      }
    }
  }
  handeye::StereoCornerSource& inner_;
  const sim::ActiveHead& head_;
  std::function<Eigen::Vector3d()> F_true_;
  Eigen::Vector3d T_true_;
};

}  // namespace

const char* to_string(HeadMode mode) { return mode == HeadMode::static_cameras ? "static" : "fixating"; }
const char* to_string(CornerMode mode) { return mode == CornerMode::rendered ? "rendered" : "analytic"; }

std::array<double, 3> one_pixel_bound_mm(double focal_mm, double baseline_m, double depth_m) {
  sim::ActiveHeadConfig h;
  h.baseline_m = baseline_m;
  h.cyclotorsion_rad = h.tilt_difference_rad = h.vertical_offset_m = 0;
  h.focal_scale_error_left = h.focal_scale_error_right = h.focal_zoom_error = 0;
  h.principal_offset_px.setZero();
  h.principal_drift_px_per_mm.setZero();
  h.k1 = 0;
  h.initial_focal_mm = focal_mm;
  h.zoom.min_focal_mm = std::min(h.zoom.min_focal_mm, focal_mm);
  h.zoom.max_focal_mm = std::max(h.zoom.max_focal_mm, focal_mm);
  sim::ActiveHead head(h, [] { return sim::Scene{}; });
  const Eigen::Vector3d p(depth_m, 0, 0);
  head.set_pan_tilt(HeadCamera::left, head.pan_tilt_toward(HeadCamera::left, p));
  head.set_pan_tilt(HeadCamera::right, head.pan_tilt_toward(HeadCamera::right, p));
  auto meas = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector2d l = *head.project(HeadCamera::left, x);
    const Eigen::Vector2d r = *head.project(HeadCamera::right, x);
    return Eigen::Vector3d(l.x(), l.y(), r.x());
  };
  Eigen::Matrix3d J;
  const double eps = 1e-5;
  for (int i = 0; i < 3; ++i) {
    // Report axis i (X right, Y up, Z depth) in head coordinates.
    Eigen::Vector3d dir_head = Eigen::Vector3d::Zero();
    if (i == 0) dir_head = -Eigen::Vector3d::UnitY();
    if (i == 1) dir_head = Eigen::Vector3d::UnitZ();
    if (i == 2) dir_head = Eigen::Vector3d::UnitX();
    J.col(i) = (meas(p + eps * dir_head) - meas(p - eps * dir_head)) / (2 * eps);
  }
  const Eigen::Matrix3d Ji = J.inverse();
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) out[i] = 1e3 * Ji.row(i).cwiseAbs().sum();
  return out;
}

TrialOutcome run_handeye_trial(const HandeyeExperimentConfig& cfg, double focal_mm, HeadMode mode, int trial) {
  std::mt19937_64 rng(splitmix(cfg.seed ^ splitmix(static_cast<std::uint64_t>(trial) + 1)));
  const World world = make_world(cfg, rng);
  sim::ActiveHeadConfig hc = make_head_config(cfg, world, rng);
  hc.zoom.min_focal_mm = std::min(hc.zoom.min_focal_mm, std::min(focal_mm, cfg.start_focal_mm));
  hc.zoom.max_focal_mm = std::max(hc.zoom.max_focal_mm, focal_mm);
  sim::CartesianArmConfig ac;
  ac.repeatability_sigma_m = cfg.arm_repeatability_m;
  ac.limits = {0.5, 2.0, 0.0};
  ac.workspace.min_base_m = Eigen::Vector3d(0.1, -0.5, -0.2);
  ac.workspace.max_base_m = Eigen::Vector3d(1.1, 0.5, 0.8);
  ac.seed = rng();
  const std::uint64_t noise_seed = rng();
  sim::CartesianArm arm(ac, world.F_start);

  auto scene_now = [&world, &arm] {
    sim::Scene s = world.base;
    s.plates.push_back(reference_at(world, arm.true_position()));
    return s;
  };
  sim::ActiveHead head(hc, scene_now);
  head.set_pan_tilt(HeadCamera::left, head.pan_tilt_toward(HeadCamera::left, world.fixation_world));
  head.set_pan_tilt(HeadCamera::right, head.pan_tilt_toward(HeadCamera::right, world.fixation_world));

  auto points = [&world, &arm] {
    const sim::Plate ref = reference_at(world, arm.true_position());
    return std::vector<std::pair<int, Eigen::Vector3d>>{{kF, plate_corner(ref, 0)},
                                                        {kRefTL, plate_corner(ref, 3)},
                                                        {kT, plate_corner(world.target, 2)},
                                                        {kTgtBR, plate_corner(world.target, 1)}};
  };

  handeye::ServoConfig sc = cfg.servo;
  sc.fixate = mode == HeadMode::fixating;
  sc.target_focal_mm = focal_mm;

  TrialOutcome out;
  const double k_true_before = head.camera(HeadCamera::left).fx;
  std::unique_ptr<handeye::StereoCornerSource> source;
  if (cfg.corners == CornerMode::analytic) {
    source = std::make_unique<AnalyticCorners>(head, points, cfg.analytic_noise_px, noise_seed);
  } else {
    // Acquisition (a detection step, not modelled): true projections ± 1.5 px.
    std::uniform_real_distribution<double> U(-1.5, 1.5);
    std::vector<handeye::TrackedCorner> corners;
    for (const auto& [id, p] : points()) {
      const auto ql = head.project(HeadCamera::left, p);
      const auto qr = head.project(HeadCamera::right, p);
      if (!ql || !qr) continue;
      corners.push_back({id, id < 10, *ql + Eigen::Vector2d(U(rng), U(rng)), *qr + Eigen::Vector2d(U(rng), U(rng))});
    }
    bool has_f = false, has_t = false;
    for (const auto& c : corners) {
      has_f |= c.id == kF;
      has_t |= c.id == kT;
    }
    if (!has_f || !has_t) {
      out.status = handeye::ServoStatus::corner_lost;
      out.reason = "corner not in view at the start";
      return out;
    }
    source = std::make_unique<handeye::PlateCornerTracker>(head, corners, kF, kT);
  }
  AuditedCorners audited(*source, head, [&world, &arm] { return plate_corner(reference_at(world, arm.true_position()), 0); },
                         world.T_world);
  const handeye::ServoResult r = handeye::ServoLoop(sc).run(arm, head, audited);
  out.status = r.status;
  out.reason = r.reason;
  out.iterations = r.iterations;
  out.moves = r.moves;
  out.measurements = r.measurements;
  out.zoom = r.zoom;
  out.k_true = head.camera(HeadCamera::left).fx / k_true_before;
  if (audited.n > 0) {
    out.tracking_bias_px = audited.sum / audited.n;
    out.tracking_rms_px = std::sqrt(audited.sum2 / audited.n);
    out.tracking_samples = audited.n;
  }
  const Eigen::Matrix3d R_head_world = world.T_world_head.linear().transpose();
  const Eigen::Vector3d err_rep = to_report(R_head_world * (arm.true_position() - world.T_world)) * 1e3;
  const Eigen::Vector3d approach = to_report(R_head_world * (world.T_world - world.F_start));
  out.error_raw_mm = err_rep;
  for (int i = 0; i < 3; ++i) out.error_mm[i] = err_rep[i] * (approach[i] >= 0 ? 1.0 : -1.0);
  return out;
}

HandeyeExperimentResult run_handeye_experiment(const HandeyeExperimentConfig& cfg) {
  HandeyeExperimentResult result;
  result.config = cfg;
  const int threads = cfg.threads > 0 ? cfg.threads : std::max(1u, std::thread::hardware_concurrency());
  for (double f : cfg.focal_mm) {
    for (HeadMode mode : cfg.modes) {
      SettingResult s;
      s.focal_mm = f;
      s.mode = mode;
      s.trials = cfg.trials;
      s.outcomes.resize(cfg.trials);
      const auto t0 = std::chrono::steady_clock::now();
      std::atomic<int> next{0};
      std::vector<std::thread> pool;
      for (int t = 0; t < std::min(threads, std::max(1, cfg.trials)); ++t) {
        pool.emplace_back([&] {
          for (int i = next++; i < cfg.trials; i = next++) s.outcomes[i] = run_handeye_trial(cfg, f, mode, i);
        });
      }
      for (auto& th : pool) th.join();
      s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::array<double, 3> bound = one_pixel_bound_mm(f, cfg.baseline_m, cfg.depth_m);
      std::array<std::vector<double>, 3> errs;
      double kl2 = 0, ki2 = 0, trk2 = 0;
      int nk = 0, nki = 0, ntrk = 0;
      for (const TrialOutcome& o : s.outcomes) {
        ++s.status_counts[handeye::to_string(o.status)];
        if (o.tracking_samples > 0) {
          trk2 += o.tracking_rms_px * o.tracking_rms_px;
          ++ntrk;
        }
        if (o.status != handeye::ServoStatus::converged) continue;
        ++s.converged;
        s.mean_iterations += o.iterations;
        s.mean_moves += o.moves;
        s.mean_measurements += o.measurements;
        for (int i = 0; i < 3; ++i) errs[i].push_back(o.error_mm[i]);
        if (o.zoom) {
          kl2 += std::pow(o.zoom->k_lens_model / o.k_true - 1, 2);
          ++nk;
          if (o.zoom->k_image_size) {
            ki2 += std::pow(*o.zoom->k_image_size / o.k_true - 1, 2);
            ++nki;
          }
        }
      }
      if (s.converged > 0) {
        s.mean_iterations /= s.converged;
        s.mean_moves /= s.converged;
        s.mean_measurements /= s.converged;
      }
      s.k_lens_error_rms = nk ? std::sqrt(kl2 / nk) : 0;
      s.k_image_error_rms = nki ? std::sqrt(ki2 / nki) : 0;
      s.tracking_rms_px = ntrk ? std::sqrt(trk2 / ntrk) : 0;
      for (int i = 0; i < 3; ++i) {
        AxisStats& a = s.axes[i];
        a.expected_max_mm = bound[i];
        const auto& e = errs[i];
        if (e.empty()) continue;
        a.max_pos_mm = std::max(0.0, *std::max_element(e.begin(), e.end()));
        a.max_neg_mm = std::min(0.0, *std::min_element(e.begin(), e.end()));
        double m = 0;
        for (double x : e) m += x;
        m /= e.size();
        double v = 0;
        for (double x : e) v += (x - m) * (x - m);
        a.mean_mm = m;
        a.std_mm = e.size() > 1 ? std::sqrt(v / (e.size() - 1)) : 0;
      }
      result.settings.push_back(std::move(s));
    }
  }
  return result;
}

nlohmann::json to_json(const HandeyeExperimentResult& r) {
  nlohmann::json settings = nlohmann::json::array();
  const char* names[3] = {"x", "y", "z"};
  for (const SettingResult& s : r.settings) {
    nlohmann::json axes;
    for (int i = 0; i < 3; ++i) {
      axes[names[i]] = {{"max_pos_mm", s.axes[i].max_pos_mm}, {"max_neg_mm", s.axes[i].max_neg_mm},
                        {"mean_mm", s.axes[i].mean_mm},       {"std_mm", s.axes[i].std_mm},
                        {"expected_max_mm", s.axes[i].expected_max_mm}};
    }
    settings.push_back({{"focal_mm", s.focal_mm},
                        {"mode", to_string(s.mode)},
                        {"trials", s.trials},
                        {"converged", s.converged},
                        {"status_counts", s.status_counts},
                        {"axes", axes},
                        {"mean_iterations", s.mean_iterations},
                        {"mean_moves", s.mean_moves},
                        {"mean_measurements", s.mean_measurements},
                        {"zoom_k_lens_model_rel_error_rms", s.k_lens_error_rms},
                        {"zoom_k_image_size_rel_error_rms", s.k_image_error_rms},
                        {"tracking_rms_px", s.tracking_rms_px},
                        {"seconds", s.seconds}});
  }
  const auto& c = r.config;
  return {{"settings", settings},
          {"config",
           {{"trials", c.trials},
            {"seed", c.seed},
            {"baseline_m", c.baseline_m},
            {"depth_m", c.depth_m},
            {"corners", to_string(c.corners)},
            {"ratio", handeye::to_string(c.servo.rsd.ratio)},
            {"update", handeye::to_string(c.servo.update)},
            {"zoom_k", handeye::to_string(c.servo.zoom_source)},
            {"vertical_offset_m", c.servo.vertical_offset_m},
            {"arm_repeatability_m", c.arm_repeatability_m},
            {"sensor", "2/3\" 8.8 x 6.6 mm, 768 x 576 px"}}}};
}

std::string to_markdown(const HandeyeExperimentResult& r, const std::string& command) {
  std::ostringstream md;
  md << std::fixed << std::setprecision(3);
  md << "### Hand-eye alignment with an uncalibrated active stereo head (paper B Figs. 2–5)\n\n";
  md << "Reproduce: `" << command << "`\n\n";
  md << "Corners: " << to_string(r.config.corners) << "; rsd ratio: " << handeye::to_string(r.config.servo.rsd.ratio)
     << "; map update: " << handeye::to_string(r.config.servo.update)
     << "; zoom factor: " << handeye::to_string(r.config.servo.zoom_source) << "; baseline " << r.config.baseline_m
     << " m; targets up to " << r.config.depth_m << " m deep; sensor 2/3\" 768×576. Errors in mm, head frame "
     << "(X right, Y up, Z depth), positive = overshoot. `1px` = error a one-pixel image error causes.\n\n";
  md << "| focal | mode | conv. | axis | max + | max − | mean | std | 1px bound |\n";
  md << "|---|---|---|---|---|---|---|---|---|\n";
  const char* names[3] = {"X", "Y", "Z"};
  for (const SettingResult& s : r.settings) {
    for (int i = 0; i < 3; ++i) {
      const AxisStats& a = s.axes[i];
      md << "| " << std::setprecision(0) << s.focal_mm << " mm | " << to_string(s.mode) << " | " << s.converged << "/"
         << s.trials << std::setprecision(3) << " | " << names[i] << " | " << a.max_pos_mm << " | " << a.max_neg_mm
         << " | " << a.mean_mm << " | " << a.std_mm << " | " << a.expected_max_mm << " |\n";
    }
  }
  md << "\n| focal | mode | moves | measurements | k lens-model err (rms) | k image-size err (rms) | tracking rms px | s |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  for (const SettingResult& s : r.settings) {
    md << "| " << std::setprecision(0) << s.focal_mm << " mm | " << to_string(s.mode) << std::setprecision(1) << " | "
       << s.mean_moves << " | " << s.mean_measurements << std::setprecision(4) << " | " << s.k_lens_error_rms << " | "
       << s.k_image_error_rms << " | " << std::setprecision(3) << s.tracking_rms_px << " | " << std::setprecision(1)
       << s.seconds << " |\n";
  }
  // Text bar plot of max |error| against the one-pixel bound (Figs. 2–3 in one).
  md << "\nMax |error| per axis (█ = 0.1 mm; | = one-pixel bound):\n\n```\n";
  for (const SettingResult& s : r.settings) {
    for (int i = 0; i < 3; ++i) {
      const double m = std::max(s.axes[i].max_pos_mm, -s.axes[i].max_neg_mm);
      const int bars = std::min(80, static_cast<int>(std::lround(m / 0.1)));
      const int bound = std::min(80, static_cast<int>(std::lround(s.axes[i].expected_max_mm / 0.1)));
      std::string line;
      for (int k = 0; k < std::max(bars, bound + 1); ++k) line += k == bound ? "|" : (k < bars ? "█" : " ");
      md << std::setprecision(0) << std::setw(2) << s.focal_mm << "mm " << std::setw(8) << to_string(s.mode) << " "
         << names[i] << " " << line << " " << std::setprecision(2) << m << "\n";
    }
  }
  md << "```\n";
  return md.str();
}

}  // namespace stereoguide::experiments
