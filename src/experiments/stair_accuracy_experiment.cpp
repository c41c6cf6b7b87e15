#include "stereoguide/experiments/stair_accuracy_experiment.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/monte_carlo.hpp"
#include "stereoguide/geometry/plane_homography.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/truth.hpp"
#include "stereoguide/stairs/stair_detector.hpp"

namespace stereoguide::experiments {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Head {
  StereoRig rig;
  Eigen::Isometry3d T_world_left;
  double height_m = 0, pitch_deg = 0, baseline_m = 0;
};

// The head ranges (height 1.4–1.7 m, pitch 20–35°, baseline 6–12 cm, focal 500–750 px,
// distortion on). The lens is one of three (focal 500, 625, 750 px), chosen by the trial index,
// so trials that share a lens share the renderer's cached ray table.
Head random_head(std::uint64_t seed, int lens) {
  std::mt19937_64 rng(seed);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  Head h;
  const int k = lens % 3;
  const double k1_left[3] = {0.6, 1.3, 1.9}, k1_right[3] = {1.5, 0.8, 1.2};
  h.baseline_m = U(0.06, 0.12);
  h.rig = sim::humanoid_head_rig(500.0 + 125.0 * k, k1_left[k], k1_right[k], h.baseline_m);
  h.height_m = U(1.4, 1.7);
  h.pitch_deg = U(20, 35);
  h.T_world_left = sim::humanoid_head_pose(h.height_m, h.pitch_deg);
  h.rig.ground = sim::ground_plane_in_camera(h.T_world_left);
  return h;
}

// Distorted left-image segments of the stair's baseline and riser-top edges, both ends in view.
std::vector<stairs::LineSegmentPx> true_edges_px(const sim::Scene& scene, const Head& h) {
  const auto kp = sim::stair_key_points(scene.stairs[0]);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> edges{
      {kp.baseline_left_world, kp.baseline_right_world}};
  for (const auto& e : kp.riser_top_edges_world) edges.push_back(e);
  std::vector<stairs::LineSegmentPx> out;
  for (const auto& [a, b] : edges) {
    const auto pa = sim::project_point(scene, h.rig.left, h.T_world_left, a, 1e-3);
    const auto pb = sim::project_point(scene, h.rig.left, h.T_world_left, b, 1e-3);
    if (pa.q_px && pb.q_px && h.rig.left.contains(*pa.q_px, 5) && h.rig.left.contains(*pb.q_px, 5))
      out.push_back({*pa.q_px, *pb.q_px});
  }
  return out;
}

// A detected segment lies on a true edge: directions within 2°, the true edge's midpoint within
// tol_px of the detected line and inside its extent.
bool on_edge(const stairs::LineSegmentPx& det, const stairs::LineSegmentPx& truth, double tol_px) {
  const Eigen::Vector2d d = (det.b - det.a).normalized(), t = (truth.b - truth.a).normalized();
  if (std::abs(d.x() * t.y() - d.y() * t.x()) > std::sin(2.0 * kDeg)) return false;
  const Eigen::Vector2d m = 0.5 * (truth.a + truth.b) - det.a;
  const double along = m.dot(d);
  return std::abs(m.x() * d.y() - m.y() * d.x()) < tol_px && along > 0 &&
         along < (det.b - det.a).norm();
}

std::vector<stairs::LineSegmentPx> detected_lines(const stairs::StairObservation& o) {
  std::vector<stairs::LineSegmentPx> det = o.family_lines_px;
  if (o.baseline_px) det.push_back(*o.baseline_px);
  return det;
}

void count_edges(const stairs::StairObservation& o, const std::vector<stairs::LineSegmentPx>& truth,
                 int& missed, int& doubled) {
  const auto det = detected_lines(o);
  for (const auto& t : truth) {
    int n = 0;
    for (const auto& l : det) n += on_edge(l, t, 1.5);
    missed += n == 0;
    doubled += n > 1;
  }
}

MethodMeasurement from_estimate(const std::optional<stairs::StairEstimate>& e,
                                const sim::StairMeasurementTruth& t) {
  MethodMeasurement m;
  if (!e) return m;
  m.ok = true;
  m.distance_error_m = e->distance_m - t.distance_m;
  m.yaw_error_deg = e->yaw_deg - t.yaw_deg;
  if (e->step_height_m) m.height_error_m = *e->step_height_m - t.step_height_m;
  return m;
}

// Dense baseline: OpenCV StereoSGBM (3-way) on the rectified pair + plane fits (see the header).
MethodMeasurement sgbm_plane_fit(const StereoRig& rig, const cv::Mat& left, const cv::Mat& right,
                                 const sim::StairMeasurementTruth& truth,
                                 const stairs::StairOptions& colour, std::uint64_t seed) {
  MethodMeasurement out;
  cv::Mat Rcv(3, 3, CV_64F), Tcv(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Rcv.at<double>(r, c) = rig.T_right_left.linear()(r, c);
    Tcv.at<double>(r) = rig.T_right_left.translation()(r);
  }
  const cv::Size size = rig.image_size();
  cv::Mat R1, R2, P1, P2, Q, m1x, m1y, m2x, m2y;
  cv::stereoRectify(rig.left.camera_matrix(), rig.left.dist_coeffs(), rig.right.camera_matrix(),
                    rig.right.dist_coeffs(), size, Rcv, Tcv, R1, R2, P1, P2, Q,
                    cv::CALIB_ZERO_DISPARITY, 0);
  cv::initUndistortRectifyMap(rig.left.camera_matrix(), rig.left.dist_coeffs(), R1, P1, size,
                              CV_32F, m1x, m1y);
  cv::initUndistortRectifyMap(rig.right.camera_matrix(), rig.right.dist_coeffs(), R2, P2, size,
                              CV_32F, m2x, m2y);
  cv::Mat l, r, lg, rg, disp, dispf, xyz, hsv, mask;
  cv::remap(left, l, m1x, m1y, cv::INTER_LINEAR);
  cv::remap(right, r, m2x, m2y, cv::INTER_LINEAR);
  cv::cvtColor(l, lg, cv::COLOR_BGR2GRAY);
  cv::cvtColor(r, rg, cv::COLOR_BGR2GRAY);
  const double fb = P1.at<double>(0, 0) * rig.T_right_left.translation().norm();
  const int num_disp =
      std::max(16, static_cast<int>(std::ceil(fb / 0.8 / 16.0)) * 16);  // down to 0.8 m
  auto sgbm = cv::StereoSGBM::create(0, num_disp, 5, 8 * 3 * 25, 32 * 3 * 25, 1, 0, 10, 100, 2,
                                     cv::StereoSGBM::MODE_SGBM_3WAY);
  sgbm->compute(lg, rg, disp);
  disp.convertTo(dispf, CV_32F, 1.0 / 16);
  cv::reprojectImageTo3D(dispf, xyz, Q, true);
  cv::cvtColor(l, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, colour.hsv_low, colour.hsv_high, mask);
  // Rectified left frame → left camera frame (X_rect = R1 X_left) → floor frame.
  Eigen::Matrix3d R1e;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) R1e(a, b) = R1.at<double>(a, b);
  const Eigen::Isometry3d T_lf = T_left_floor(*rig.ground), T_fl = T_lf.inverse();
  std::vector<Eigen::Vector3d> pts;
  for (int v = 0; v < xyz.rows; ++v)
    for (int u = 0; u < xyz.cols; ++u) {
      if (!mask.at<unsigned char>(v, u) || dispf.at<float>(v, u) <= 0) continue;
      const cv::Vec3f p = xyz.at<cv::Vec3f>(v, u);
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) || p[2] <= 0 ||
          p[2] > 20)
        continue;
      const Eigen::Vector3d pf = T_fl * (R1e.transpose() * Eigen::Vector3d(p[0], p[1], p[2]));
      if (pf.z() > -0.05 && pf.z() < 0.8) pts.push_back(pf);
    }
  if (pts.size() < 50) return out;
  // The first riser: its dense points just above the stair colour's lower edge (per column, the
  // 6 rows above the lowest stair-coloured pixel), where SGBM has the floor texture next to it.
  // Risers are vertical, so these points lie on a line of the floor plane: RANSAC (1.5 cm band,
  // seeded), the best-supported line refitted (TLS) on its inliers.
  std::vector<Eigen::Vector2d> q;
  for (int u = 0; u < mask.cols; ++u) {
    int v_low = -1;
    for (int v = mask.rows - 1; v >= 0; --v)
      if (mask.at<unsigned char>(v, u)) {
        v_low = v;
        break;
      }
    for (int v = v_low - 6; v_low > 0 && v < v_low; ++v) {
      if (v < 0 || dispf.at<float>(v, u) <= 0) continue;
      const cv::Vec3f p = xyz.at<cv::Vec3f>(v, u);
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) || p[2] <= 0 ||
          p[2] > 20)
        continue;
      const Eigen::Vector3d pf = T_fl * (R1e.transpose() * Eigen::Vector3d(p[0], p[1], p[2]));
      if (pf.z() > -0.03 && pf.z() < 0.3) q.push_back(pf.head<2>());
    }
  }
  if (q.size() < 50) return out;
  std::mt19937_64 rng(seed);
  struct Found {
    std::vector<int> inliers;
  };
  std::vector<Found> lines;
  std::vector<char> used(q.size(), 0);
  for (int l = 0; l < 1; ++l) {
    std::vector<int> best;
    std::uniform_int_distribution<std::size_t> pick(0, q.size() - 1);
    for (int it = 0; it < 300; ++it) {
      const std::size_t i = pick(rng), k = pick(rng);
      if (used[i] || used[k] || (q[i] - q[k]).norm() < 0.05) continue;
      const Eigen::Vector2d d = (q[k] - q[i]).normalized(), nrm(-d.y(), d.x());
      // A riser seen from the robot faces it within ±60° (the pipeline's baseline has the same
      // limit); this also rejects the streaks that depth noise draws along the viewing rays.
      if (std::abs(nrm.x()) < 0.5) continue;
      std::vector<int> in;
      for (std::size_t m = 0; m < q.size(); ++m)
        if (!used[m] && std::abs(nrm.dot(q[m] - q[i])) < 0.015) in.push_back(static_cast<int>(m));
      if (in.size() > best.size()) best = std::move(in);
    }
    if (best.size() < 20) break;
    for (int m : best) used[static_cast<std::size_t>(m)] = 1;
    lines.push_back({best});
  }
  if (lines.empty()) return out;
  auto fit = [&](const std::vector<int>& idx, Eigen::Vector2d& c, Eigen::Vector2d& dir) {
    c.setZero();
    for (int m : idx) c += q[static_cast<std::size_t>(m)];
    c /= static_cast<double>(idx.size());
    Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
    for (int m : idx)
      S += (q[static_cast<std::size_t>(m)] - c) * (q[static_cast<std::size_t>(m)] - c).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
    dir = es.eigenvectors().col(1);
  };
  Eigen::Vector2d c = Eigen::Vector2d::Zero(), dir = Eigen::Vector2d::UnitX();
  const std::vector<int>& riser = lines[0].inliers;
  fit(riser, c, dir);
  Eigen::Vector2d away(-dir.y(), dir.x());
  if (away.dot(c) < 0) away = -away;
  // First tread height from the stair points 3–15 cm behind the first riser.
  std::vector<double> tz;
  for (const auto& p : pts) {
    const double behind = away.dot(p.head<2>() - c);
    if (behind > 0.03 && behind < 0.15 && p.z() > 0.02) tz.push_back(p.z());
  }
  if (tz.size() < 10) return out;
  // The tread is horizontal: the most populated 5 mm height bin there (textureless paint makes
  // SGBM smear part of the face toward the floor, so a median would be biased low), refined by
  // the mean within ±1 cm.
  constexpr double kBin = 0.005;
  std::vector<int> hist(static_cast<std::size_t>(0.8 / kBin) + 1, 0);
  for (double z : tz) ++hist[static_cast<std::size_t>(std::min(z, 0.8) / kBin)];
  const int peak = static_cast<int>(std::max_element(hist.begin(), hist.end()) - hist.begin());
  double zs = 0;
  int zn = 0;
  for (double z : tz)
    if (std::abs(z - (peak + 0.5) * kBin) < 0.01) {
      zs += z;
      ++zn;
    }
  const double h = zs / std::max(1, zn);
  double tmin = 1e300, tmax = -1e300;
  for (int m : riser) {
    tmin = std::min(tmin, dir.dot(q[static_cast<std::size_t>(m)] - c));
    tmax = std::max(tmax, dir.dot(q[static_cast<std::size_t>(m)] - c));
  }
  const Eigen::Vector2d a2 = c + tmin * dir, b2 = c + tmax * dir;
  const auto m = stairs::measure_floor_line(*rig.ground, T_lf * Eigen::Vector3d(a2.x(), a2.y(), 0),
                                            T_lf * Eigen::Vector3d(b2.x(), b2.y(), 0));
  out.ok = true;
  out.distance_error_m = m.distance_m - truth.distance_m;
  out.yaw_error_deg = m.yaw_deg - truth.yaw_deg;
  out.height_error_m = h - truth.step_height_m;
  return out;
}

StairAccuracyTrial run_trial(const StairAccuracyConfig& cfg, int index) {
  const int n_per = cfg.detections_per_distance;
  const double dist = cfg.distances_m[static_cast<std::size_t>(index / n_per)];
  const int j = index % n_per;
  for (std::uint64_t attempt = 0;; ++attempt) {
    const std::uint64_t s =
        cfg.seed * 1000003ULL + static_cast<std::uint64_t>(index) * 7919ULL + attempt * 104729ULL;
    Head h = random_head(s, j);
    std::mt19937_64 rng(s ^ 0x9e3779b97f4a7c15ULL);
    const double yaw = std::uniform_real_distribution<double>(-20, 20)(rng);
    sim::Scene scene = sim::default_stair_scene(dist, yaw, 3);
    scene.spheres.clear();
    const auto truth = sim::stair_measurement_truth(scene.stairs[0], h.rig.left, h.T_world_left);
    // The stair must be measurable: both baseline ends in view (else redraw the head, bounded).
    const auto kp = sim::stair_key_points(scene.stairs[0]);
    bool visible = true;
    for (const auto& p : {kp.baseline_left_world, kp.baseline_right_world}) {
      const auto pp = sim::project_point(scene, h.rig.left, h.T_world_left, p, 1e-3);
      visible = visible && pp.q_px && h.rig.left.contains(*pp.q_px, 10);
    }
    if (!visible && attempt < 40) continue;
    StairAccuracyTrial t;
    // No head of the ranges (with this trial's lens) sees the baseline at this distance, e.g. a
    // long focal length at 1 m: not a detection failure, the stair is simply out of view.
    t.in_view = visible;
    t.distance_m = dist;
    t.true_distance_m = truth.distance_m;
    t.true_yaw_deg = truth.yaw_deg;
    t.true_step_height_m = truth.step_height_m;
    t.focal_px = h.rig.left.fx;
    t.height_m = h.height_m;
    t.pitch_deg = h.pitch_deg;
    t.baseline_m = h.baseline_m;
    if (!t.in_view) return t;
    auto ro = sim::default_render_options(s);
    ro.noise_sigma = cfg.noise_sigma;
    const auto img = sim::render_stereo(scene, h.rig, h.T_world_left, ro);
    auto t0 = Clock::now();
    const auto obs = stairs::detect_stairs(h.rig, img.left, img.right);
    t.pipeline_ms = ms_since(t0);
    stairs::StairOptions nms;
    nms.peak_detector = stairs::PeakDetector::nms;
    const auto obs_nms = stairs::detect_stairs(h.rig, img.left, img.right, nms);
    t.found_nms = obs_nms.found;
    if (obs.found) {
      t.methods[0] = from_estimate(obs.floor_constraint, truth);
      t.methods[1] = from_estimate(obs.triangulation, truth);
    }
    const auto edges = true_edges_px(scene, h);
    t.edges_in_view = static_cast<int>(edges.size());
    count_edges(obs, edges, t.missed_enhanced, t.doubled_enhanced);
    count_edges(obs_nms, edges, t.missed_nms, t.doubled_nms);
    if (cfg.sgbm) {
      t0 = Clock::now();
      t.methods[2] = sgbm_plane_fit(h.rig, img.left, img.right, truth, {}, s);
      t.sgbm_ms = ms_since(t0);
    }
    return t;
  }
}

SeparationPoint run_separation(const StairAccuracyConfig& cfg, int index) {
  SeparationPoint sp;
  sp.rise_m = cfg.separation_rises_m[static_cast<std::size_t>(index)];
  Head h;
  h.rig = sim::humanoid_head_rig();
  h.T_world_left = sim::humanoid_head_pose(1.6, 28.0);
  h.rig.ground = sim::ground_plane_in_camera(h.T_world_left);
  sim::Scene scene = sim::default_stair_scene(cfg.separation_distance_m, 0.0, 3);
  scene.spheres.clear();
  scene.stairs[0].rise_m = sp.rise_m;
  const auto edges = true_edges_px(scene, h);
  if (edges.size() < 2) return sp;
  const auto& base = edges[0];
  const auto& top = edges[1];
  const Eigen::Vector2d d = (base.b - base.a).normalized();
  const Eigen::Vector2d m = 0.5 * (top.a + top.b) - base.a;
  sp.separation_px = std::abs(m.x() * d.y() - m.y() * d.x());
  auto ro = sim::default_render_options(cfg.seed * 31 + static_cast<std::uint64_t>(index));
  ro.noise_sigma = cfg.noise_sigma;
  const auto img = sim::render_stereo(scene, h.rig, h.T_world_left, ro);
  const double tol = std::min(1.0, sp.separation_px / 3.0);
  auto separated = [&](stairs::PeakDetector pd, double window_deg) {
    stairs::StairOptions o;
    o.peak_detector = pd;
    o.hough_gradient_window_deg = window_deg;
    // Only the lines matter here (a rise of a few mm is below the step-height and off-plane gates).
    o.require_off_plane = false;
    const auto obs = stairs::detect_stairs(h.rig, img.left, img.right, o);
    const auto det = detected_lines(obs);
    // Two distinct detected lines, one on each edge.
    for (std::size_t a = 0; a < det.size(); ++a)
      if (on_edge(det[a], base, tol))
        for (std::size_t b = 0; b < det.size(); ++b)
          if (b != a && on_edge(det[b], top, tol)) return true;
    return false;
  };
  sp.separated_enhanced = separated(stairs::PeakDetector::enhanced, 15);
  sp.separated_nms = separated(stairs::PeakDetector::nms, 15);
  sp.separated_enhanced_full_theta = separated(stairs::PeakDetector::enhanced, 90);
  sp.separated_nms_full_theta = separated(stairs::PeakDetector::nms, 90);
  return sp;
}

std::optional<double> min_separation(const std::vector<SeparationPoint>& pts,
                                     bool SeparationPoint::*flag) {
  std::vector<SeparationPoint> s = pts;
  std::sort(s.begin(), s.end(),
            [](const auto& a, const auto& b) { return a.separation_px < b.separation_px; });
  std::optional<double> best;
  for (int k = static_cast<int>(s.size()) - 1; k >= 0; --k) {
    if (s[k].separation_px <= 0) continue;
    if (!(s[k].*flag)) break;
    best = s[k].separation_px;
  }
  return best;
}

// The peak-detector study and timing totals over all trials, as JSON and markdown both report them.
struct PeakStudyTotals {
  int edges = 0, missed_enhanced = 0, doubled_enhanced = 0, missed_nms = 0, doubled_nms = 0,
      found_nms = 0;
  double mean_pipeline_ms = 0, mean_sgbm_ms = 0;  // per trial with the baseline in view
};

PeakStudyTotals peak_study_totals(const StairAccuracyResult& r) {
  PeakStudyTotals k;
  double pipe = 0, sg = 0, in_view = 0;
  for (const auto& t : r.trials) {
    k.edges += t.edges_in_view;
    k.missed_enhanced += t.missed_enhanced;
    k.doubled_enhanced += t.doubled_enhanced;
    k.missed_nms += t.missed_nms;
    k.doubled_nms += t.doubled_nms;
    k.found_nms += t.found_nms;
    pipe += t.pipeline_ms;
    sg += t.sgbm_ms;
    in_view += t.in_view;
  }
  in_view = std::max(in_view, 1.0);
  k.mean_pipeline_ms = pipe / in_view;
  k.mean_sgbm_ms = sg / in_view;
  return k;
}

}  // namespace

const char* to_string(StairMethod m) {
  switch (m) {
    case StairMethod::floor_constraint:
      return "floor_constraint";
    case StairMethod::triangulation:
      return "triangulation";
    case StairMethod::sgbm_plane_fit:
      return "sgbm_plane_fit";
  }
  return "?";
}

StairAccuracyResult run_stair_accuracy_experiment(const StairAccuracyConfig& config) {
  if (config.distances_m.empty() || config.detections_per_distance < 1)
    throw Error("need at least one distance and one detection per distance", "stair accuracy");
  const auto t0 = Clock::now();
  StairAccuracyResult res;
  res.config = config;
  const int n = static_cast<int>(config.distances_m.size()) * config.detections_per_distance;
  // Each trial derives its head, yaw and noise from (seed, index) itself (run_trial), as it did
  // before the shared runner: the runner's own trial seed is not used, so results are unchanged.
  res.trials = run_trials(n, config.threads, config.seed, [&](const Trial& t) {
                 return run_trial(config, t.index);
               }).value();
  for (std::size_t d = 0; d < config.distances_m.size(); ++d) {
    StairAccuracyRow row;
    row.distance_m = config.distances_m[d];
    for (int j = 0; j < config.detections_per_distance; ++j) {
      const auto& t = res.trials[d * static_cast<std::size_t>(config.detections_per_distance) +
                                 static_cast<std::size_t>(j)];
      if (!t.in_view) {
        ++row.out_of_view;
        continue;
      }
      ++row.trials;
      for (int m = 0; m < kStairMethods; ++m) {
        const auto& mm = t.methods[m];
        if (!mm.ok) continue;
        ++row.found[m];
        const double dp = 100.0 * std::abs(mm.distance_error_m) / t.true_distance_m,
                     dy = std::abs(mm.yaw_error_deg);
        row.mean_abs_distance_pct[m] += dp;
        row.max_abs_distance_pct[m] = std::max(row.max_abs_distance_pct[m], dp);
        row.mean_abs_yaw_deg[m] += dy;
        row.max_abs_yaw_deg[m] = std::max(row.max_abs_yaw_deg[m], dy);
        if (mm.height_error_m) row.mean_abs_height_mm[m] += 1000.0 * std::abs(*mm.height_error_m);
      }
    }
    for (int m = 0; m < kStairMethods; ++m)
      if (row.found[m] > 0) {
        row.mean_abs_distance_pct[m] /= row.found[m];
        row.mean_abs_yaw_deg[m] /= row.found[m];
        row.mean_abs_height_mm[m] /= row.found[m];
      }
    res.rows.push_back(row);
  }
  res.separation =
      run_trials(static_cast<int>(config.separation_rises_m.size()), config.threads, config.seed,
                 [&](const Trial& t) { return run_separation(config, t.index); })
          .value();
  res.min_separation_enhanced_px =
      min_separation(res.separation, &SeparationPoint::separated_enhanced);
  res.min_separation_nms_px = min_separation(res.separation, &SeparationPoint::separated_nms);
  res.min_separation_enhanced_full_theta_px =
      min_separation(res.separation, &SeparationPoint::separated_enhanced_full_theta);
  res.min_separation_nms_full_theta_px =
      min_separation(res.separation, &SeparationPoint::separated_nms_full_theta);
  res.seconds = ms_since(t0) / 1000.0;
  return res;
}

nlohmann::json to_json(const StairAccuracyResult& r) {
  nlohmann::json j;
  j["distances_m"] = r.config.distances_m;
  j["detections_per_distance"] = r.config.detections_per_distance;
  j["seed"] = r.config.seed;
  j["seconds"] = r.seconds;
  for (const auto& row : r.rows) {
    nlohmann::json jr;
    jr["distance_m"] = row.distance_m;
    jr["trials"] = row.trials;
    jr["out_of_view"] = row.out_of_view;
    for (int m = 0; m < kStairMethods; ++m) {
      jr[to_string(static_cast<StairMethod>(m))] = {
          {"found", row.found[m]},
          {"mean_abs_distance_pct", row.mean_abs_distance_pct[m]},
          {"max_abs_distance_pct", row.max_abs_distance_pct[m]},
          {"mean_abs_yaw_deg", row.mean_abs_yaw_deg[m]},
          {"max_abs_yaw_deg", row.max_abs_yaw_deg[m]},
          {"mean_abs_step_height_mm", row.mean_abs_height_mm[m]}};
    }
    j["rows"].push_back(jr);
  }
  const PeakStudyTotals totals = peak_study_totals(r);
  const int edges = totals.edges, me = totals.missed_enhanced, de = totals.doubled_enhanced,
            mn = totals.missed_nms, dn = totals.doubled_nms, fn = totals.found_nms;
  j["peak_detectors"] = {{"stair_edges_in_view", edges},
                         {"enhanced", {{"missed", me}, {"doubled", de}}},
                         {"nms", {{"missed", mn}, {"doubled", dn}, {"stairs_found", fn}}}};
  nlohmann::json sep = nlohmann::json::array();
  for (const auto& s : r.separation)
    sep.push_back({{"rise_m", s.rise_m},
                   {"separation_px", s.separation_px},
                   {"enhanced", s.separated_enhanced},
                   {"nms", s.separated_nms},
                   {"enhanced_full_theta", s.separated_enhanced_full_theta},
                   {"nms_full_theta", s.separated_nms_full_theta}});
  j["separation"] = sep;
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json();
  };
  j["min_separation_px"] = {{"enhanced", opt(r.min_separation_enhanced_px)},
                            {"nms", opt(r.min_separation_nms_px)},
                            {"enhanced_full_theta", opt(r.min_separation_enhanced_full_theta_px)},
                            {"nms_full_theta", opt(r.min_separation_nms_full_theta_px)}};
  j["mean_wall_ms"] = {{"pipeline", totals.mean_pipeline_ms},
                       {"sgbm_plane_fit", totals.mean_sgbm_ms}};
  return j;
}

std::string to_markdown(const StairAccuracyResult& r, const std::string& command) {
  std::ostringstream md;
  char buf[512];
  md << "Paper A Fig. 12 reproduced: stair measurement error against distance, "
     << r.config.detections_per_distance
     << " rendered detections per distance (random humanoid head: height 1.4–1.7 m, pitch 20–35°, "
        "baseline "
        "6–12 cm, focal 500–750 px, distortion on, "
     << r.config.noise_sigma
     << " grey-level noise; stair yaw ±20°). Same images for the three methods.\n\n";
  md << "Command: `" << command << "` (" << r.seconds << " s)\n\n";
  md << "`found` counts the scenes whose baseline is in view; a trial whose lens sees no baseline "
        "at that distance "
        "with any head of the ranges (e.g. 750 px at 1 m) is listed as out of view.\n\n";
  md << "| distance (m) | method | found | mean \\|Δd\\| (%) | max \\|Δd\\| (%) | mean \\|Δyaw\\| "
        "(°) | max \\|Δyaw\\| (°) | mean \\|Δh\\| (mm) |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : r.rows)
    for (int m = 0; m < kStairMethods; ++m) {
      if (m == 2 && !r.config.sgbm) continue;
      if (m == 0 && row.out_of_view > 0) {
        std::snprintf(buf, sizeof buf, "| %.1f | (out of view) | %d of %d | | | | | |\n",
                      row.distance_m, row.out_of_view, row.out_of_view + row.trials);
        md << buf;
      }
      if (row.found[m] == 0) {
        std::snprintf(buf, sizeof buf, "| %.1f | %s | 0/%d | – | – | – | – | – |\n", row.distance_m,
                      to_string(static_cast<StairMethod>(m)), row.trials);
      } else {
        std::snprintf(buf, sizeof buf, "| %.1f | %s | %d/%d | %.3f | %.3f | %.3f | %.3f | %.2f |\n",
                      row.distance_m, to_string(static_cast<StairMethod>(m)), row.found[m],
                      row.trials, row.mean_abs_distance_pct[m], row.max_abs_distance_pct[m],
                      row.mean_abs_yaw_deg[m], row.max_abs_yaw_deg[m], row.mean_abs_height_mm[m]);
      }
      md << buf;
    }
  const PeakStudyTotals totals = peak_study_totals(r);
  const int edges = totals.edges, me = totals.missed_enhanced, de = totals.doubled_enhanced,
            mn = totals.missed_nms, dn = totals.doubled_nms, fn = totals.found_nms;
  std::snprintf(buf, sizeof buf,
                "\nMean wall time per pair in this (parallel, shared-machine) run: pipeline %.1f "
                "ms, SGBM + plane fit %.1f "
                "ms (single-core CPU times: `sg_bench --benchmark_filter=Stairs`).\n",
                totals.mean_pipeline_ms, totals.mean_sgbm_ms);
  md << buf;
  md << "\n**Hough peak detectors (docs/methods.md A4)** on the same scenes, " << edges
     << " stair edges in view (baseline and riser tops):\n\n";
  md << "| detector | missed edges | doubled edges | stairs found |\n|---|---|---|---|\n";
  int fe = 0;
  int in_view = 0;
  for (const auto& t : r.trials) {
    fe += t.methods[0].ok;
    in_view += t.in_view;
  }
  md << "| enhanced (paper A Eq. 12) | " << me << " | " << de << " | " << fe << "/" << in_view
     << " |\n";
  md << "| plain NMS (HoughLines-like) | " << mn << " | " << dn << " | " << fn << "/" << in_view
     << " |\n";
  md << "\nSeparation of two parallel edges (baseline and first riser top; the rise shrunk, stair "
        "at "
     << r.config.separation_distance_m << " m straight ahead, default head):\n\n";
  md << "| rise (mm) | separation (px) | enhanced | NMS | enhanced, full-θ votes | NMS, full-θ "
        "votes |\n"
        "|---|---|---|---|---|---|\n";
  auto yn = [](bool b) { return b ? "two lines" : "merged/missed"; };
  for (const auto& s : r.separation) {
    std::snprintf(buf, sizeof buf, "| %.0f | %.2f | %s | %s | %s | %s |\n", 1000 * s.rise_m,
                  s.separation_px, yn(s.separated_enhanced), yn(s.separated_nms),
                  yn(s.separated_enhanced_full_theta), yn(s.separated_nms_full_theta));
    md << buf;
  }
  auto fmt = [](const std::optional<double>& v) {
    if (!v) return std::string("none");
    char b[32];
    std::snprintf(b, sizeof b, "%.2f px", *v);
    return std::string(b);
  };
  md << "\nSmallest separation from which on every larger one gives two lines: enhanced "
     << fmt(r.min_separation_enhanced_px) << ", plain NMS " << fmt(r.min_separation_nms_px)
     << " (pipeline voting, ±15° of the gradient); with full-θ votes (standard transform) enhanced "
     << fmt(r.min_separation_enhanced_full_theta_px) << ", plain NMS "
     << fmt(r.min_separation_nms_full_theta_px) << ".\n";
  return md.str();
}

cv::Mat error_vs_distance_plot(const StairAccuracyResult& r, int width_px, int height_px) {
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 70, right = 20, top = 30, bottom = 50;
  const double x0 = r.config.distances_m.front() - 0.25, x1 = r.config.distances_m.back() + 0.25;
  const double y0 = -3.0, y1 = 2.0;  // log10 of percent: 0.001 % … 100 %
  auto px = [&](double d, double pct) {
    const double ly = std::clamp(std::log10(std::max(pct, 1e-3)), y0, y1);
    return cv::Point(static_cast<int>(left + (d - x0) / (x1 - x0) * (width_px - left - right)),
                     static_cast<int>(top + (y1 - ly) / (y1 - y0) * (height_px - top - bottom)));
  };
  cv::rectangle(img, cv::Point(left, top), cv::Point(width_px - right, height_px - bottom),
                cv::Scalar(0, 0, 0), 1);
  for (double ly = y0; ly <= y1 + 1e-9; ly += 1) {
    const cv::Point p = px(x0, std::pow(10, ly));
    cv::line(img, p, cv::Point(width_px - right, p.y), cv::Scalar(220, 220, 220), 1);
    char b[16];
    std::snprintf(b, sizeof b, "%g%%", std::pow(10, ly));
    cv::putText(img, b, cv::Point(5, p.y + 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0),
                1, cv::LINE_AA);
  }
  for (double d : r.config.distances_m) {
    const cv::Point p = px(d, 1e-2);
    char b[16];
    std::snprintf(b, sizeof b, "%.1f", d);
    cv::putText(img, b, cv::Point(p.x - 10, height_px - bottom + 18), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(img, "distance (m)", cv::Point(width_px / 2 - 40, height_px - 10),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, "mean |distance error| (log scale)", cv::Point(left, 20),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const cv::Scalar colours[kStairMethods] = {cv::Scalar(0, 140, 0), cv::Scalar(200, 80, 0),
                                             cv::Scalar(0, 0, 200)};
  for (int m = 0; m < kStairMethods; ++m) {
    if (m == 2 && !r.config.sgbm) continue;
    std::vector<cv::Point> poly;
    for (const auto& row : r.rows)
      if (row.found[m] > 0) poly.push_back(px(row.distance_m, row.mean_abs_distance_pct[m]));
    if (poly.size() > 1) cv::polylines(img, poly, false, colours[m], 2, cv::LINE_AA);
    for (const auto& p : poly) cv::circle(img, p, 3, colours[m], -1, cv::LINE_AA);
    cv::putText(img, to_string(static_cast<StairMethod>(m)),
                cv::Point(width_px - right - 150, top + 18 + 16 * m), cv::FONT_HERSHEY_SIMPLEX,
                0.45, colours[m], 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace stereoguide::experiments
