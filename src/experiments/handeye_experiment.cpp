#include "stereoguide/experiments/handeye_experiment.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <thread>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/monte_carlo.hpp"
#include "stereoguide/geometry/triangulation.hpp"
#include "stereoguide/handeye/plate_corner_tracker.hpp"
#include "stereoguide/handeye/relative_disparity.hpp"
#include "stereoguide/sim/active_head.hpp"
#include "stereoguide/sim/cartesian_arm.hpp"

namespace stereoguide::experiments {

namespace {

using robot::HeadCamera;

// The target depth the world's offsets and the servo's coarse probe are sized for (the paper's
// setting, METHODS B3); nearer targets scale both down (make_world, run_trial).
constexpr double kPaperDepthM = 2.05;
double near_target_scale(const HandeyeExperimentConfig& cfg) {
  return std::min(1.0, cfg.depth_m / kPaperDepthM);
}

// Corner ids: reference plate 0 BL (= F), 3 TL; target plate 12 TR (= T), 11 BR.
constexpr int kF = 0, kRefTL = 3, kT = 12, kTgtBR = 11;

Eigen::Vector3d plate_corner(const sim::Plate& p, int corner) {
  const double x = (corner == 1 || corner == 2) ? p.width_m : 0.0;
  const double y = (corner == 2 || corner == 3) ? p.height_m : 0.0;
  return p.T_world_plate * Eigen::Vector3d(x, y, 0);
}

struct World {
  sim::Scene base;       // without the reference plate
  sim::Plate reference;  // pose relative to the arm point: T_world_plate = translate(F) · R
  Eigen::Matrix3d R_world_ref;
  // The task points in their plates' frames: the corners (0, 0) and (w, h), or the X-corners
  // printed near them. The arm's point F is the reference plate's.
  Eigen::Vector3d F_local = Eigen::Vector3d::Zero(), T_local = Eigen::Vector3d::Zero();
  sim::Plate target;
  Eigen::Vector3d T_world;  // target corner
  Eigen::Vector3d F_start;
  Eigen::Isometry3d T_world_head;
  Eigen::Vector3d fixation_world;
};

sim::Plate reference_at(const World& w, const Eigen::Vector3d& F) {
  sim::Plate p = w.reference;
  p.T_world_plate = Eigen::Isometry3d::Identity();
  p.T_world_plate.linear() = w.R_world_ref;
  p.T_world_plate.translation() = F - w.R_world_ref * w.F_local;
  return p;
}

// Plate facing the head (plate z toward the head), x to the head's right, yawed by yaw_rad.
Eigen::Matrix3d plate_rotation(const Eigen::Isometry3d& T_world_head, double yaw_rad) {
  Eigen::Matrix3d R_head_plate;
  R_head_plate.col(0) = Eigen::Vector3d(0, -1, 0);
  R_head_plate.col(1) = Eigen::Vector3d(0, 0, 1);
  R_head_plate.col(2) = Eigen::Vector3d(-1, 0, 0);
  return T_world_head.linear() *
         Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_head_plate;
}

// Head frame (x fwd, y left, z up) → report axes X right, Y up, Z depth.
Eigen::Vector3d to_report(const Eigen::Vector3d& v_head) {
  return {-v_head.y(), v_head.z(), v_head.x()};
}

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
  // The offsets below are the paper's, for targets up to 2.05 m; nearer targets get them scaled by
  // depth, so the start stays in the view as it is in the paper's setting (unscaled at 0.8 m, a
  // start up to 15 cm above the target left the 25 mm view in a third of the trials).
  const double near = near_target_scale(cfg);
  // Target corner within the static view at every focal length: depth ∈ [depth − 0.1, depth].
  const Eigen::Vector3d t_off_paper(0.05 * U(rng), 0.05 * U(rng), 0.04 * U(rng));
  const Eigen::Vector3d t_off_head = near * t_off_paper;
  w.T_world = c_ws + R * t_off_head;
  w.target.width_m = 0.090;
  w.target.height_m = 0.094;
  w.target.thickness_m = cfg.plate_thickness_m;
  w.target.corner_radius_m = cfg.plate_corner_radius_m;
  w.target.material.albedo_rgb = {0.10, 0.10, 0.12};
  w.reference = w.target;
  w.reference.material.albedo_rgb = {0.14, 0.12, 0.10};
  w.T_local = Eigen::Vector3d(w.target.width_m, w.target.height_m, 0);
  if (cfg.corners == CornerMode::xcorner) {
    const double c = cfg.mark_inset_m;
    w.F_local = Eigen::Vector3d(c, c, 0);
    w.T_local -= Eigen::Vector3d(c, c, 0);
    w.reference.marks.push_back({.center_m = w.F_local.head<2>(), .square_m = cfg.mark_square_m});
    w.target.marks.push_back({.center_m = w.T_local.head<2>(), .square_m = cfg.mark_square_m});
  }
  const Eigen::Matrix3d R_tgt =
      plate_rotation(w.T_world_head, cfg.max_plate_yaw_deg * kDeg * U(rng));
  w.target.T_world_plate = Eigen::Isometry3d::Identity();
  w.target.T_world_plate.linear() = R_tgt;
  w.target.T_world_plate.translation() = w.T_world - R_tgt * w.T_local;
  w.R_world_ref = plate_rotation(w.T_world_head, cfg.max_plate_yaw_deg * kDeg * U(rng));
  // Start: above the target (paper: the reference approaches with a vertical offset), anywhere
  // around.
  const Eigen::Vector3d f_off_paper(0.12 * U(rng), 0.12 * U(rng), 0.10 + 0.05 * U(rng));
  const Eigen::Vector3d f_off_head = near * f_off_paper;
  w.F_start = w.T_world + R * f_off_head;
  w.base.floor.enabled = false;
  w.base.background_rgb = {0.72, 0.72, 0.70};
  w.base.plates.push_back(w.target);
  return w;
}

sim::ActiveHeadConfig make_head_config(const HandeyeExperimentConfig& cfg, const World& w,
                                       std::mt19937_64& rng) {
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
  h.render.noise_sigma = cfg.image_noise_grey;
  h.pan_tilt_sigma_rad = cfg.pan_tilt_sigma_rad;
  return h;
}

// True projections + Gaussian noise (CornerMode::analytic).
class AnalyticCorners final : public handeye::StereoCornerSource {
 public:
  AnalyticCorners(const sim::ActiveHead& head,
                  std::function<std::vector<std::pair<int, Eigen::Vector3d>>()> points,
                  double sigma_px, std::uint64_t seed)
      : head_(head), points_(std::move(points)), sigma_(sigma_px), rng_(seed) {}
  handeye::MeasurementOutcome measure(handeye::PointSet /*points: all are free here*/) override {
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
      const handeye::StereoPixel sp{*ql + Eigen::Vector2d(n(rng_), n(rng_)),
                                    *qr + Eigen::Vector2d(n(rng_), n(rng_))};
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
  handeye::MeasurementOutcome measure(handeye::PointSet points) override {
    handeye::MeasurementOutcome o = inner_.measure(points);
    last_F_true = F_true_();
    if (o) {
      add(o.value->reference, last_F_true);
      add(o.value->target, T_true_);
    }
    return o;
  }
  void expect_motion(handeye::PointGroup g, const handeye::ImageMotion& l,
                     const handeye::ImageMotion& r) override {
    inner_.expect_motion(g, l, r);
  }
  double sum = 0, sum2 = 0;
  int n = 0;
  Eigen::Vector3d last_F_true = Eigen::Vector3d::Zero();  // at the latest measurement

 private:
  void add(const handeye::StereoPixel& q, const Eigen::Vector3d& p) {
    const auto ql = head_.project(HeadCamera::left, p);
    const auto qr = head_.project(HeadCamera::right, p);
    if (!ql || !qr) return;
    for (const Eigen::Vector2d& d :
         {Eigen::Vector2d(q.left_px - *ql), Eigen::Vector2d(q.right_px - *qr)}) {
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

const char* to_string(HeadMode mode) {
  return mode == HeadMode::static_cameras ? "static" : "fixating";
}
const char* to_string(CornerMode mode) {
  switch (mode) {
    case CornerMode::xcorner:
      return "xcorner";
    case CornerMode::rendered:
      return "rendered";
    case CornerMode::analytic:
      return "analytic";
  }
  return "?";
}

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
  // Eigen's closed-form 3×3 inverse for the values (the published bounds), the LU only to refuse
  // a singular J.
  const bool invertible = Eigen::FullPivLU<Eigen::Matrix3d>(J).isInvertible();
  const Eigen::Matrix3d Ji =
      invertible ? Eigen::Matrix3d(J.inverse()) : Eigen::Matrix3d::Constant(NAN);
  if (!Ji.allFinite()) {
    throw Error(
        "the one-pixel bound is undefined: the image coordinates do not determine depth at "
        "baseline " +
            std::to_string(baseline_m) + " m, depth " + std::to_string(depth_m) + " m",
        "baseline_m");
  }
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) out[i] = 1e3 * Ji.row(i).cwiseAbs().sum();
  return out;
}

namespace {

// The world head after calibration: what actually changed (METHODS B3 robustness comparison).
sim::ActiveHeadConfig perturbed(sim::ActiveHeadConfig h, const CalibrationPerturbation& p) {
  h.focal_scale_error_left += p.focal_rel;
  h.focal_scale_error_right += p.focal_rel;
  h.baseline_m *= 1.0 + p.baseline_rel;
  h.pan_difference_rad += p.vergence_deg * kDeg;
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() = p.head_shift_m;
  moved.linear() =
      Eigen::AngleAxisd(p.head_yaw_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  h.T_world_head = h.T_world_head * moved;
  return h;
}

std::vector<std::pair<int, Eigen::Vector3d>> trial_points(const World& world,
                                                          const sim::CartesianArm& arm) {
  const sim::Plate ref = reference_at(world, arm.true_position());
  return {{kF, arm.true_position()},
          {kRefTL, plate_corner(ref, 3)},
          {kT, world.T_world},
          {kTgtBR, plate_corner(world.target, 1)}};
}

// The corner source of a trial: analytic projections or the tracker on rendered patches, acquired
// around the true projections ± 1.5 px (acquisition is a detection step, not modelled). nullptr
// when F or T is not in view.
std::unique_ptr<handeye::StereoCornerSource> make_source(const HandeyeExperimentConfig& cfg,
                                                         sim::ActiveHead& head, const World& world,
                                                         const sim::CartesianArm& arm,
                                                         std::uint64_t noise_seed,
                                                         std::mt19937_64& rng) {
  auto points = [&world, &arm] { return trial_points(world, arm); };
  if (cfg.corners == CornerMode::analytic)
    return std::make_unique<AnalyticCorners>(head, points, cfg.analytic_noise_px, noise_seed);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  std::vector<handeye::TrackedCorner> corners;
  bool has_f = false, has_t = false;
  for (const auto& [id, p] : points()) {
    const auto ql = head.project(HeadCamera::left, p);
    const auto qr = head.project(HeadCamera::right, p);
    if (!ql || !qr) continue;
    const bool mark = cfg.corners == CornerMode::xcorner && (id == kF || id == kT);
    corners.push_back({id, id < 10, *ql + Eigen::Vector2d(U(rng), U(rng)),
                       *qr + Eigen::Vector2d(U(rng), U(rng)),
                       mark ? handeye::CornerKind::x_corner : handeye::CornerKind::plate_corner});
    has_f |= id == kF;
    has_t |= id == kT;
  }
  if (!has_f || !has_t) return nullptr;
  return std::make_unique<handeye::PlateCornerTracker>(head, corners, kF, kT);
}

Eigen::Vector3d report_error_mm(const World& world, const Eigen::Vector3d& p_world) {
  return to_report(world.T_world_head.linear().transpose() * (p_world - world.T_world)) * 1e3;
}

// Where an ideal (noise-free, unbiased) corner detector finds a thick plate's corner in one camera:
// the image corner of the plate's *silhouette*. A vertical or horizontal side face of thickness t
// that the camera can see (camera outside the plane of that face) moves the silhouette edge out
// to the back edge (z = −t); otherwise it is the front edge. The two cameras of a 940 mm baseline
// see opposite side faces (left camera the plates' left faces, right camera the right ones), so
// the stereo pair's "corner" is not one 3-D point (the view-dependent bias measured in
// docs/results/handeye.md).
// The corner is the intersection of the two projected edge lines (the refiner extrapolates the
// straight edges past the rounded tip the same way), each taken through points 0 and 8 mm along the
// edge (locally straight under the lens distortion).
std::optional<Eigen::Vector2d> silhouette_corner(const sim::ActiveHead& head, HeadCamera cam,
                                                 const sim::Plate& p, int corner) {
  const double xe = (corner == 1 || corner == 2) ? p.width_m : 0.0;
  const double ye = (corner == 2 || corner == 3) ? p.height_m : 0.0;
  const double sx = xe > 0 ? -1.0 : 1.0,
               sy = ye > 0 ? -1.0 : 1.0;  // along the edges, into the plate
  const Eigen::Vector3d c = p.T_world_plate.inverse() * head.T_world_camera(cam).translation();
  const bool sees_x_face = xe > 0 ? c.x() > xe : c.x() < xe;  // the side face of the vertical edge
  const bool sees_y_face = ye > 0 ? c.y() > ye : c.y() < ye;  // ... of the horizontal edge
  const double zv = sees_x_face ? -p.thickness_m : 0.0, zh = sees_y_face ? -p.thickness_m : 0.0;
  const double step = 0.008;
  const auto q = [&](double x, double y, double z) {
    return head.project(cam, p.T_world_plate * Eigen::Vector3d(x, y, z));
  };
  const auto a0 = q(xe, ye, zv), a1 = q(xe, ye + sy * step, zv);  // vertical edge
  const auto b0 = q(xe, ye, zh), b1 = q(xe + sx * step, ye, zh);  // horizontal edge
  if (!a0 || !a1 || !b0 || !b1) return std::nullopt;
  // a0 + s (a1 − a0) = b0 + r (b1 − b0)
  Eigen::Matrix2d A;
  A.col(0) = *a1 - *a0;
  A.col(1) = -(*b1 - *b0);
  if (std::abs(A.determinant()) < 1e-9) return std::nullopt;
  const Eigen::Vector2d sr = A.inverse() * (*b0 - *a0);
  return *a0 + sr[0] * (*a1 - *a0);
}

// The map (and F's image Jacobian) that the coarse probe — three orthogonal moves of probe_m from
// the start — would give on a rig `rel` different from the real head (baseline and both focal
// lengths × (1 + rel); same joints and zoom), measured with exact projections: the deliberately
// wrong start map of HandeyeExperimentConfig::start_map_rig_error. Δe = −M d (image_robot_map.hpp).
std::optional<handeye::InitialMap> map_from_other_rig(const HandeyeExperimentConfig& cfg,
                                                      const World& world, sim::ActiveHeadConfig hc,
                                                      const sim::ActiveHead& real, double probe_m) {
  const double rel = cfg.start_map_rig_error;
  hc.baseline_m *= 1.0 + rel;
  hc.focal_scale_error_left += rel;
  hc.focal_scale_error_right += rel;
  hc.initial_focal_mm = real.focal_mm();
  sim::ActiveHead other(hc, [] { return sim::Scene{}; });
  for (HeadCamera c : {HeadCamera::left, HeadCamera::right})
    other.set_pan_tilt(c, real.pan_tilt(c));
  const robot::SensorSpec sn = other.sensor();
  const Eigen::Vector2d centre(sn.centre_u_px(), sn.centre_v_px());
  handeye::RsdOptions rsd = cfg.servo.rsd;
  if (rsd.ratio == handeye::RatioMode::common_fit) rsd.ratio = handeye::RatioMode::unity;
  const auto pixels = [&](const Eigen::Vector3d& p) -> std::optional<handeye::StereoPixel> {
    const auto l = other.project(HeadCamera::left, p), r = other.project(HeadCamera::right, p);
    if (!l || !r) return std::nullopt;
    return handeye::StereoPixel{*l, *r};
  };
  const auto t = pixels(world.T_world);
  const auto f0 = pixels(world.F_start);
  if (!t || !f0) return std::nullopt;
  const auto e0 = handeye::pseudo_image_error(*t, *f0, {}, {centre, centre}, rsd);
  if (!e0) return std::nullopt;
  handeye::InitialMap m;
  for (int i = 0; i < 3; ++i) {
    const auto f = pixels(world.F_start + probe_m * Eigen::Vector3d::Unit(i));
    if (!f) return std::nullopt;
    const auto e = handeye::pseudo_image_error(*t, *f, {}, {centre, centre}, rsd);
    if (!e) return std::nullopt;
    m.M.col(i) = -(*e.value - *e0.value) / probe_m;
    m.J.col(i) << (f->left_px - f0->left_px) / probe_m, (f->right_px - f0->right_px) / probe_m;
  }
  return m;
}

// The part of the final error that the plates' side faces cause (first order, through the map the
// final move used): the final move is d = M⁻¹ e_measured, so a feature error δe = e(silhouette
// corners) − e(true front-face corners) at the last measurement lands as M⁻¹ δe. Report frame, mm,
// not yet overshoot-signed; nullopt if it cannot be formed.
std::optional<Eigen::Vector3d> side_face_error_mm(const HandeyeExperimentConfig& cfg,
                                                  const World& world, const sim::ActiveHead& head,
                                                  const Eigen::Vector3d& F_before,
                                                  const Eigen::Matrix3d& M) {
  const sim::Plate ref = reference_at(world, F_before);
  handeye::StereoPixel f_sil, t_sil, f_true, t_true;
  for (HeadCamera cam : {HeadCamera::left, HeadCamera::right}) {
    const auto fs = silhouette_corner(head, cam, ref, 0),
               ts = silhouette_corner(head, cam, world.target, 2);
    const auto ft = head.project(cam, plate_corner(ref, 0)), tt = head.project(cam, world.T_world);
    if (!fs || !ts || !ft || !tt) return std::nullopt;
    (cam == HeadCamera::left ? f_sil.left_px : f_sil.right_px) = *fs;
    (cam == HeadCamera::left ? t_sil.left_px : t_sil.right_px) = *ts;
    (cam == HeadCamera::left ? f_true.left_px : f_true.right_px) = *ft;
    (cam == HeadCamera::left ? t_true.left_px : t_true.right_px) = *tt;
  }
  const robot::SensorSpec sn = head.sensor();
  const Eigen::Vector2d c(sn.centre_u_px(), sn.centre_v_px());
  const handeye::ImageCentres centres{c, c};
  handeye::RsdOptions rsd = cfg.servo.rsd;
  if (rsd.ratio == handeye::RatioMode::common_fit)
    rsd.ratio = handeye::RatioMode::unity;  // no auxiliary points here
  const auto e_sil = handeye::pseudo_image_error(t_sil, f_sil, {}, centres, rsd);
  const auto e_true = handeye::pseudo_image_error(t_true, f_true, {}, centres, rsd);
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
  if (!e_sil || !e_true || !lu.isInvertible()) return std::nullopt;
  const Eigen::Vector3d dw_base = lu.solve(Eigen::Vector3d(*e_sil.value - *e_true.value));
  return to_report(world.T_world_head.linear().transpose() * dw_base) * 1e3;
}

// Calibrated look-then-move positioning with the calibration of the *unperturbed* head: measure
// F and T (frames_fine frames) at the start focal length (where both are in view; at the final
// focal F may start outside the static view), triangulate with the calibrated stereo model
// (intrinsics, extrinsics and head-to-robot pose as they were at calibration), then either command
// the reference point onto T (absolute) or move it by T − F (relative), open loop.
void run_calibrated(const HandeyeExperimentConfig& cfg, const World& world,
                    const sim::ActiveHeadConfig& hc_nominal, const sim::ActiveHeadConfig& hc_world,
                    const sim::CartesianArmConfig& ac, std::uint64_t noise_seed,
                    std::uint64_t acquisition_seed, TrialOutcome& out) {
  sim::CartesianArm arm(ac, world.F_start);
  sim::ActiveHead head(hc_world, [&world, &arm] {
    sim::Scene s = world.base;
    s.plates.push_back(reference_at(world, arm.true_position()));
    return s;
  });
  sim::ActiveHead calibrated(hc_nominal, [] { return sim::Scene{}; });
  for (HeadCamera c : {HeadCamera::left, HeadCamera::right}) {
    const robot::PanTilt pt = calibrated.pan_tilt_toward(c, world.fixation_world);
    calibrated.set_pan_tilt(c, pt);
    head.set_pan_tilt(c, pt);
  }
  calibrated.set_focal_mm(cfg.start_focal_mm);
  head.set_focal_mm(cfg.start_focal_mm);
  std::mt19937_64 rng(acquisition_seed);
  auto source = make_source(cfg, head, world, arm, noise_seed, rng);
  if (!source) return;
  handeye::StereoPixel f = {}, t = {};
  const int frames = std::max(1, cfg.servo.frames_fine);
  for (int k = 0; k < frames; ++k) {
    const handeye::MeasurementOutcome m = source->measure(handeye::PointSet::key);
    if (!m) return;
    f.left_px += m.value->reference.left_px / frames;
    f.right_px += m.value->reference.right_px / frames;
    t.left_px += m.value->target.left_px / frames;
    t.right_px += m.value->target.right_px / frames;
  }
  StereoRig rig;
  rig.left = calibrated.camera(HeadCamera::left);
  rig.right = calibrated.camera(HeadCamera::right);
  const Eigen::Isometry3d T_world_left = calibrated.T_world_camera(HeadCamera::left);
  rig.T_right_left = calibrated.T_world_camera(HeadCamera::right).inverse() * T_world_left;
  const auto pf = triangulate_linear(rig, f.left_px, f.right_px);
  const auto pt = triangulate_linear(rig, t.left_px, t.right_px);
  if (!pf || !pt) return;
  const Eigen::Vector3d F_est = T_world_left * pf->p_left, T_est = T_world_left * pt->p_left;
  if (arm.move_to(T_est)) return;
  arm.wait_until_done(cfg.servo.settle_timeout_s);
  out.calibrated_absolute_error_mm = report_error_mm(world, arm.true_position());
  sim::CartesianArm arm_rel(ac, world.F_start);
  if (arm_rel.move_by(T_est - F_est)) return;
  arm_rel.wait_until_done(cfg.servo.settle_timeout_s);
  out.calibrated_relative_error_mm = report_error_mm(world, arm_rel.true_position());
}

TrialOutcome run_trial(const HandeyeExperimentConfig& cfg, double focal_mm, HeadMode mode,
                       int trial, const CalibrationPerturbation* perturbation) {
  std::mt19937_64 rng(trial_seed(cfg.seed, static_cast<std::uint64_t>(trial)));
  const World world = make_world(cfg, rng);
  sim::ActiveHeadConfig hc = make_head_config(cfg, world, rng);
  // The servo loop only zooms in (toward the final focal length): a final focal length below the
  // start one is the start itself, so the trial would run at start_focal_mm while it is reported
  // (and its one-pixel bound computed) at focal_mm. Such a setting starts at its final focal
  // length.
  hc.initial_focal_mm = std::min(cfg.start_focal_mm, focal_mm);
  hc.zoom.min_focal_mm = std::min(hc.zoom.min_focal_mm, std::min(focal_mm, cfg.start_focal_mm));
  hc.zoom.max_focal_mm = std::max(hc.zoom.max_focal_mm, focal_mm);
  const sim::ActiveHeadConfig hc_world = perturbation ? perturbed(hc, *perturbation) : hc;
  sim::CartesianArmConfig ac;
  ac.repeatability_sigma_m = cfg.arm_repeatability_m;
  ac.limits = {0.5, 2.0, 0.0};
  ac.workspace.min_base_m = Eigen::Vector3d(0.1, -0.5, -0.2);
  ac.workspace.max_base_m = Eigen::Vector3d(1.1, 0.5, 0.8);
  ac.seed = rng();
  const std::uint64_t noise_seed = rng();
  const std::uint64_t acquisition_seed = rng();
  sim::CartesianArm arm(ac, world.F_start);

  TrialOutcome out;
  if (perturbation) run_calibrated(cfg, world, hc, hc_world, ac, noise_seed, acquisition_seed, out);

  sim::ActiveHead head(hc_world, [&world, &arm] {
    sim::Scene s = world.base;
    s.plates.push_back(reference_at(world, arm.true_position()));
    return s;
  });
  // Joint commands as at calibration (a moved head keeps its joint angles).
  const sim::ActiveHead nominal(hc, [] { return sim::Scene{}; });
  head.set_pan_tilt(HeadCamera::left,
                    nominal.pan_tilt_toward(HeadCamera::left, world.fixation_world));
  head.set_pan_tilt(HeadCamera::right,
                    nominal.pan_tilt_toward(HeadCamera::right, world.fixation_world));

  handeye::ServoConfig sc = cfg.servo;
  sc.fixate = mode == HeadMode::fixating;
  sc.target_focal_mm = focal_mm;
  // The coarse probe moves are made before any map exists, so the tracker cannot predict them:
  // their image motion (∝ probe / depth) must stay inside its patch. The configured probe is sized
  // for the paper's 2.05 m; nearer targets get a proportionally smaller one (at 0.8 m the 6 mm
  // probe moved corners ~17 px at 25 mm and every trial lost them).
  sc.coarse_probe_m = cfg.servo.coarse_probe_m * near_target_scale(cfg);

  if (cfg.start_map_rig_error > 0) {
    sc.initial_map = map_from_other_rig(cfg, world, hc, head, sc.coarse_probe_m);
    if (!sc.initial_map) {
      out.status = handeye::ServoStatus::corner_lost;
      out.reason = "corner not in view of the other rig at the start";
      return out;
    }
  }

  const double k_true_before = head.camera(HeadCamera::left).fx;
  std::mt19937_64 acquisition_rng(acquisition_seed);
  std::unique_ptr<handeye::StereoCornerSource> source =
      make_source(cfg, head, world, arm, noise_seed, acquisition_rng);
  if (!source) {
    out.status = handeye::ServoStatus::corner_lost;
    out.reason = "corner not in view at the start";
    return out;
  }
  AuditedCorners audited(
      *source, head, [&arm] { return arm.true_position(); }, world.T_world);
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
  const Eigen::Vector3d err_rep = report_error_mm(world, arm.true_position());
  const Eigen::Vector3d approach =
      to_report(world.T_world_head.linear().transpose() * (world.T_world - world.F_start));
  out.error_raw_mm = err_rep;
  for (int i = 0; i < 3; ++i) out.error_mm[i] = err_rep[i] * (approach[i] >= 0 ? 1.0 : -1.0);
  if (r.status == handeye::ServoStatus::converged) {
    // The final move is the only move after the last measurement (feedback off).
    const Eigen::Vector3d vis = report_error_mm(world, audited.last_F_true + r.final_move_base_m);
    for (int i = 0; i < 3; ++i) out.visual_error_mm[i] = vis[i] * (approach[i] >= 0 ? 1.0 : -1.0);
    // Analytic corners are the true front-face projections: no side faces in the measurement.
    const auto sf = cfg.corners == CornerMode::rendered
                        ? side_face_error_mm(cfg, world, head, audited.last_F_true, r.M)
                        : std::optional<Eigen::Vector3d>{};
    if (sf) {
      Eigen::Vector3d signed_sf;
      for (int i = 0; i < 3; ++i) signed_sf[i] = (*sf)[i] * (approach[i] >= 0 ? 1.0 : -1.0);
      out.side_face_error_mm = signed_sf;
    }
  }
  return out;
}

std::pair<double, double> mean_std(const std::vector<double>& x) {
  if (x.empty()) return {0, 0};
  double m = 0, v = 0;
  for (double a : x) m += a;
  m /= static_cast<double>(x.size());
  for (double a : x) v += (a - m) * (a - m);
  return {m, x.size() > 1 ? std::sqrt(v / static_cast<double>(x.size() - 1)) : 0.0};
}

}  // namespace

TrialOutcome run_handeye_trial(const HandeyeExperimentConfig& cfg, double focal_mm, HeadMode mode,
                               int trial) {
  return run_trial(cfg, focal_mm, mode, trial, nullptr);
}

TrialOutcome run_handeye_trial(const HandeyeExperimentConfig& cfg, double focal_mm, HeadMode mode,
                               int trial, const CalibrationPerturbation& perturbation) {
  return run_trial(cfg, focal_mm, mode, trial, &perturbation);
}

HandeyeExperimentResult run_handeye_experiment(const HandeyeExperimentConfig& cfg) {
  HandeyeExperimentResult result;
  result.config = cfg;
  result.config.progress = nullptr;  // the listener need not outlive the run
  const int total = cfg.trials * static_cast<int>(cfg.focal_mm.size() * cfg.modes.size());
  // Before any trial runs: a geometry without a bound fails now, not after the Monte-Carlo run.
  std::vector<std::array<double, 3>> bounds;
  for (double f : cfg.focal_mm)
    bounds.push_back(one_pixel_bound_mm(f, cfg.baseline_m, cfg.depth_m));
  std::atomic<int> done{0};
  for (std::size_t fi = 0; fi < cfg.focal_mm.size(); ++fi) {
    const double f = cfg.focal_mm[fi];
    for (HeadMode mode : cfg.modes) {
      SettingResult s;
      s.focal_mm = f;
      s.mode = mode;
      s.trials = cfg.trials;
      s.outcomes.resize(cfg.trials);
      const auto t0 = std::chrono::steady_clock::now();
      run_indexed(cfg.trials, cfg.threads, [&](int i) {
        s.outcomes[i] = run_handeye_trial(cfg, f, mode, i);
        if (cfg.progress) cfg.progress(++done, total);
      });
      s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::array<double, 3>& bound = bounds[fi];
      std::array<std::vector<double>, 3> errs, raw, vis, sf, rest;
      double kl2 = 0, ki2 = 0, trk2 = 0;
      int nk = 0, nki = 0, ntrk = 0;
      for (const TrialOutcome& o : s.outcomes) {
        ++s.status_counts[handeye::to_string(o.status)];
        if (o.tracking_samples > 0) {
          trk2 += o.tracking_rms_px * o.tracking_rms_px;
          ++ntrk;
        }
        if (o.status != handeye::ServoStatus::converged) {
          ++s.failure_reasons[o.reason.empty() ? handeye::to_string(o.status) : o.reason];
          continue;
        }
        ++s.converged;
        s.mean_iterations += o.iterations;
        s.mean_moves += o.moves;
        s.mean_measurements += o.measurements;
        for (int i = 0; i < 3; ++i) {
          errs[i].push_back(o.error_mm[i]);
          raw[i].push_back(o.error_raw_mm[i]);
          vis[i].push_back(o.visual_error_mm[i]);
          if (o.side_face_error_mm) {
            sf[i].push_back((*o.side_face_error_mm)[i]);
            rest[i].push_back(o.error_mm[i] - (*o.side_face_error_mm)[i]);
          }
        }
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
        const auto [rm, rs] = mean_std(raw[i]);
        s.raw_mean_mm[i] = rm;
        s.raw_std_mm[i] = rs;
        s.visual_std_mm[i] = mean_std(vis[i]).second;
        s.side_face_std_mm[i] = mean_std(sf[i]).second;
        s.without_side_face_std_mm[i] = mean_std(rest[i]).second;
      }
      result.settings.push_back(std::move(s));
    }
  }
  return result;
}

std::vector<CalibrationPerturbation> default_perturbations() {
  std::vector<CalibrationPerturbation> p(8);
  p[0].name = "none";
  p[1].name = "focal +2 %";
  p[1].focal_rel = 0.02;
  p[2].name = "focal -2 %";
  p[2].focal_rel = -0.02;
  p[3].name = "baseline +1 %";
  p[3].baseline_rel = 0.01;
  p[4].name = "baseline -1 %";
  p[4].baseline_rel = -0.01;
  p[5].name = "vergence +0.5 deg";
  p[5].vergence_deg = 0.5;
  p[6].name = "vergence -0.5 deg";
  p[6].vergence_deg = -0.5;
  p[7].name = "head moved 10 mm, 1 deg";
  p[7].head_shift_m = Eigen::Vector3d(0, 0.01, 0);
  p[7].head_yaw_deg = 1.0;
  return p;
}

std::string focal_text(double focal_mm) {
  std::ostringstream o;
  o << focal_mm;
  return o.str();
}

namespace {

ErrorSummary summarise(const std::vector<Eigen::Vector3d>& errors) {
  ErrorSummary s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  double sum2 = 0;
  for (const Eigen::Vector3d& e : errors) {
    sum2 += e.squaredNorm();
    s.max_mm = std::max(s.max_mm, e.norm());
    s.mean_mm += e / static_cast<double>(errors.size());
  }
  s.rms_mm = std::sqrt(sum2 / static_cast<double>(errors.size()));
  return s;
}

nlohmann::json to_json(const ErrorSummary& s) {
  return {{"count", s.count},
          {"rms_mm", s.rms_mm},
          {"max_mm", s.max_mm},
          {"mean_mm", {s.mean_mm.x(), s.mean_mm.y(), s.mean_mm.z()}}};
}
}  // namespace

RobustnessResult run_robustness_experiment(
    const HandeyeExperimentConfig& cfg, const std::vector<CalibrationPerturbation>& perturbations) {
  SG_EXPECTS(!cfg.focal_mm.empty());
  RobustnessResult result;
  result.config = cfg;
  result.focal_mm = cfg.focal_mm.back();
  result.config.progress = nullptr;  // the listener need not outlive the run
  const auto t0 = std::chrono::steady_clock::now();
  const int total = cfg.trials * static_cast<int>(perturbations.size());
  std::atomic<int> done{0};
  for (const CalibrationPerturbation& p : perturbations) {
    std::vector<TrialOutcome> outcomes(static_cast<std::size_t>(cfg.trials));
    run_indexed(cfg.trials, cfg.threads, [&](int i) {
      outcomes[static_cast<std::size_t>(i)] =
          run_handeye_trial(cfg, result.focal_mm, HeadMode::static_cameras, i, p);
      if (cfg.progress) cfg.progress(++done, total);
    });
    RobustnessRow row;
    row.perturbation = p;
    row.trials = cfg.trials;
    std::vector<Eigen::Vector3d> unc, cabs, crel;
    for (const TrialOutcome& o : outcomes) {
      if (o.status == handeye::ServoStatus::converged) unc.push_back(o.error_raw_mm);
      if (o.calibrated_absolute_error_mm) cabs.push_back(*o.calibrated_absolute_error_mm);
      if (o.calibrated_relative_error_mm) crel.push_back(*o.calibrated_relative_error_mm);
    }
    row.uncalibrated = summarise(unc);
    row.calibrated_absolute = summarise(cabs);
    row.calibrated_relative = summarise(crel);
    result.rows.push_back(row);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

nlohmann::json to_json(const RobustnessResult& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const RobustnessRow& row : r.rows) {
    const CalibrationPerturbation& p = row.perturbation;
    rows.push_back({{"perturbation", p.name},
                    {"focal_rel", p.focal_rel},
                    {"baseline_rel", p.baseline_rel},
                    {"vergence_deg", p.vergence_deg},
                    {"head_shift_m", {p.head_shift_m.x(), p.head_shift_m.y(), p.head_shift_m.z()}},
                    {"head_yaw_deg", p.head_yaw_deg},
                    {"trials", row.trials},
                    {"uncalibrated", to_json(row.uncalibrated)},
                    {"calibrated_absolute", to_json(row.calibrated_absolute)},
                    {"calibrated_relative", to_json(row.calibrated_relative)}});
  }
  return {{"robustness", rows},
          {"config",
           {{"trials", r.config.trials},
            {"seed", r.config.seed},
            {"focal_mm", r.focal_mm},
            {"mode", "static"},
            {"corners", to_string(r.config.corners)},
            {"baseline_m", r.config.baseline_m},
            {"depth_m", r.config.depth_m},
            {"seconds", r.seconds}}}};
}

std::string to_markdown(const RobustnessResult& r, const std::string& command) {
  std::ostringstream md;
  md << std::fixed << std::setprecision(3);
  md << "### Robustness to calibration error: uncalibrated servoing vs calibrated "
        "triangulation\n\n";
  md << "Reproduce: `" << command << "`\n\n";
  md << "Static cameras at " << focal_text(r.focal_mm) << " mm, corners "
     << to_string(r.config.corners) << ", " << r.config.trials
     << " trials, the same worlds in every row. The head is calibrated exactly, then the world "
        "changes "
     << "as the row says. *Uncalibrated*: this module's servo loop on the changed head. "
        "*Calibrated "
     << "absolute*: measure at the start focal length (both corners in view), triangulate T with "
        "the old calibration, map it into the robot frame with the old "
     << "head-to-robot pose, command the reference point there (look-then-move). *Calibrated "
     << "relative*: triangulate F and T, move by T − F. Final 3-D |error| in mm (rms / max over "
        "trials; "
     << "n = trials with a result).\n\n";
  md << "| after calibration | uncalibrated rms | max | n | calibrated absolute rms | max | "
        "calibrated relative rms | max |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  for (const RobustnessRow& row : r.rows) {
    md << "| " << row.perturbation.name << " | " << row.uncalibrated.rms_mm << " | "
       << row.uncalibrated.max_mm << " | " << row.uncalibrated.count << "/" << row.trials << " | "
       << row.calibrated_absolute.rms_mm << " | " << row.calibrated_absolute.max_mm << " | "
       << row.calibrated_relative.rms_mm << " | " << row.calibrated_relative.max_mm << " |\n";
  }
  md << "\n" << std::setprecision(1) << r.seconds << " s wall.\n";
  return md.str();
}

nlohmann::json to_json(const HandeyeExperimentResult& r) {
  nlohmann::json settings = nlohmann::json::array();
  const char* names[3] = {"x", "y", "z"};
  for (const SettingResult& s : r.settings) {
    nlohmann::json axes;
    // Error statistics exist only over converged trials: with none they are null, not zeros that
    // read as a perfect result.
    const auto stat = [&s](double v) {
      return s.converged > 0 ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    for (int i = 0; i < 3; ++i) {
      axes[names[i]] = {{"max_pos_mm", stat(s.axes[i].max_pos_mm)},
                        {"max_neg_mm", stat(s.axes[i].max_neg_mm)},
                        {"mean_mm", stat(s.axes[i].mean_mm)},
                        {"std_mm", stat(s.axes[i].std_mm)},
                        {"expected_max_mm", s.axes[i].expected_max_mm}};
    }
    settings.push_back(
        {{"focal_mm", s.focal_mm},
         {"mode", to_string(s.mode)},
         {"trials", s.trials},
         {"converged", s.converged},
         {"status_counts", s.status_counts},
         {"failure_reasons", s.failure_reasons},
         {"axes", axes},
         {"mean_iterations", stat(s.mean_iterations)},
         {"mean_moves", stat(s.mean_moves)},
         {"mean_measurements", stat(s.mean_measurements)},
         {"zoom_k_lens_model_rel_error_rms", s.k_lens_error_rms},
         {"zoom_k_image_size_rel_error_rms", s.k_image_error_rms},
         {"tracking_rms_px", s.tracking_rms_px},
         {"raw_mean_mm", {s.raw_mean_mm.x(), s.raw_mean_mm.y(), s.raw_mean_mm.z()}},
         {"raw_std_mm", {s.raw_std_mm.x(), s.raw_std_mm.y(), s.raw_std_mm.z()}},
         {"visual_std_mm", {s.visual_std_mm.x(), s.visual_std_mm.y(), s.visual_std_mm.z()}},
         {"side_face_std_mm",
          {s.side_face_std_mm.x(), s.side_face_std_mm.y(), s.side_face_std_mm.z()}},
         {"without_side_face_std_mm",
          {s.without_side_face_std_mm.x(), s.without_side_face_std_mm.y(),
           s.without_side_face_std_mm.z()}},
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
            {"after_zoom", handeye::to_string(c.servo.after_zoom)},
            {"start_map_rig_error", c.start_map_rig_error},
            {"mark_square_m", c.mark_square_m},
            {"mark_inset_m", c.mark_inset_m},
            {"vertical_offset_m", c.servo.vertical_offset_m},
            {"arm_repeatability_m", c.arm_repeatability_m},
            {"plate_thickness_m", c.plate_thickness_m},
            {"image_noise_grey", c.image_noise_grey},
            {"pan_tilt_sigma_rad", c.pan_tilt_sigma_rad},
            {"analytic_noise_px", c.analytic_noise_px},
            {"sensor", "2/3\" 8.8 x 6.6 mm, 768 x 576 px"}}}};
}

std::string to_markdown(const HandeyeExperimentResult& r, const std::string& command) {
  std::ostringstream md;
  md << std::fixed << std::setprecision(3);
  md << "### Hand-eye alignment with an uncalibrated active stereo head (paper B Figs. 2–5)\n\n";
  md << "Reproduce: `" << command << "`\n\n";
  md << "Corners: " << to_string(r.config.corners)
     << "; rsd ratio: " << handeye::to_string(r.config.servo.rsd.ratio)
     << "; map update: " << handeye::to_string(r.config.servo.update)
     << "; zoom factor: " << handeye::to_string(r.config.servo.zoom_source)
     << "; after the zoom: " << handeye::to_string(r.config.servo.after_zoom);
  if (r.config.corners == CornerMode::xcorner)
    md << "; X-corners of " << r.config.mark_square_m * 1e3 << " mm squares, "
       << r.config.mark_inset_m * 1e3 << " mm inside the plates' corners";
  if (r.config.start_map_rig_error > 0)
    md << "; start map probed on a rig " << r.config.start_map_rig_error * 100
       << " % different (baseline, focal lengths)";
  md << "; baseline " << r.config.baseline_m << " m; targets up to " << r.config.depth_m
     << " m deep; sensor 2/3\" 768×576. Errors in mm, head frame "
     << "(X right, Y up, Z depth), positive = overshoot. `1px` = error a one-pixel image error "
        "causes.\n\n";
  md << "| focal | mode | conv. | axis | max + | max − | mean | std | 1px bound |\n";
  md << "|---|---|---|---|---|---|---|---|---|\n";
  const char* names[3] = {"X", "Y", "Z"};
  for (const SettingResult& s : r.settings) {
    for (int i = 0; i < 3; ++i) {
      const AxisStats& a = s.axes[i];
      md << "| " << focal_text(s.focal_mm) << " mm | " << to_string(s.mode) << " | " << s.converged
         << "/" << s.trials << std::setprecision(3) << " | " << names[i] << " | ";
      if (s.converged > 0) {
        md << a.max_pos_mm << " | " << a.max_neg_mm << " | " << a.mean_mm << " | " << a.std_mm;
      } else {
        md << "— | — | — | —";  // no converged trial: no error to show
      }
      md << " | " << a.expected_max_mm << " |\n";
    }
  }
  md << "\n| focal | mode | moves | measurements | k lens-model err (rms) | k image-size err (rms) "
        "| tracking rms px | s |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  for (const SettingResult& s : r.settings) {
    md << "| " << focal_text(s.focal_mm) << " mm | " << to_string(s.mode) << std::setprecision(1)
       << " | ";
    if (s.converged > 0) {
      md << s.mean_moves << " | " << s.mean_measurements;
    } else {
      md << "— | —";
    }
    md << std::setprecision(4) << " | " << s.k_lens_error_rms << " | " << s.k_image_error_rms
       << " | " << std::setprecision(3) << s.tracking_rms_px << " | " << std::setprecision(1)
       << s.seconds << " |\n";
  }
  if (r.config.corners == CornerMode::rendered) {
    // What the error is made of (docs/results/handeye.md, "What limits the depth error").
    md << "\nWhat limits the error: std (mm) of the error, of the error vision commanded (without "
          "the final "
       << "move's execution error, arm repeatability " << std::setprecision(0)
       << r.config.arm_repeatability_m * 1e6 << " µm), of the part the plates' "
       << std::setprecision(2) << r.config.plate_thickness_m * 1e3
       << " mm side faces cause (the two cameras see opposite side faces, so a silhouette corner "
          "is "
       << "not the same 3-D point in both images; fixed in mm, independent of focal length), and "
          "of the rest "
       << "(error − side-face part: image noise, sampling, map):\n\n";
    md << "| focal | mode | axis | error | vision only | side faces | rest "
          "|\n|---|---|---|---|---|---|---|\n";
    for (const SettingResult& s : r.settings) {
      for (int i = 0; i < 3; ++i) {
        md << "| " << focal_text(s.focal_mm) << " mm | " << to_string(s.mode) << " | " << names[i]
           << std::setprecision(3) << " | ";
        if (s.converged > 0) {
          md << s.axes[i].std_mm << " | " << s.visual_std_mm[i] << " | " << s.side_face_std_mm[i]
             << " | " << s.without_side_face_std_mm[i] << " |\n";
        } else {
          md << "— | — | — | — |\n";
        }
      }
    }
  }
  // Text bar plots in the style of the paper's Figs. 2–5: per axis the largest negative (left of
  // 0) and positive (right) error, scaled so the brackets sit at ∓ the one-pixel bound; a bar
  // beyond its bracket exceeds the bound. `m` marks the mean.
  md << "\nLargest negative / positive error per axis, scaled to the one-pixel bound "
     << "([ and ] = ∓ bound, 20 characters each; m = mean):\n\n```\n";
  constexpr int kHalf = 20, kOver = 8;  // bars beyond the bound show up to kOver characters more
  for (const SettingResult& s : r.settings) {
    for (int i = 0; i < 3; ++i) {
      const AxisStats& a = s.axes[i];
      if (s.converged == 0) {
        md << std::setw(2) << focal_text(s.focal_mm) << "mm " << std::setw(8) << to_string(s.mode)
           << " " << names[i] << "  no converged trial\n";
        continue;
      }
      const double scale = a.expected_max_mm > 0 ? kHalf / a.expected_max_mm : 0;
      const int neg = std::min(kHalf + kOver, static_cast<int>(std::lround(-a.max_neg_mm * scale)));
      const int pos = std::min(kHalf + kOver, static_cast<int>(std::lround(a.max_pos_mm * scale)));
      const int mean = std::clamp(static_cast<int>(std::lround(a.mean_mm * scale)), -kHalf - kOver,
                                  kHalf + kOver);
      std::string line;
      for (int k = -kHalf - kOver; k <= kHalf + kOver; ++k) {
        const bool bar = (k < 0 && -k <= neg) || (k > 0 && k <= pos);
        const char* c = bar ? "█" : " ";
        if (!bar && (k == -kHalf - 1 || k == kHalf + 1)) c = k < 0 ? "[" : "]";
        if (k == mean && k != 0) c = "m";
        if (k == 0) c = "|";
        line.append(c);
      }
      md << std::setw(2) << focal_text(s.focal_mm) << "mm " << std::setw(8) << to_string(s.mode)
         << " " << names[i] << " " << std::setprecision(2) << std::setw(6) << a.max_neg_mm << " "
         << line << " " << a.max_pos_mm << "  (bound " << a.expected_max_mm << ")\n";
    }
  }
  md << "```\n";
  return md.str();
}

}  // namespace stereoguide::experiments
