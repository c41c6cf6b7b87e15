#include "stereoguide/handeye/servo_loop.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "stereoguide/core/error.hpp"

namespace stereoguide::handeye {

void validate_servo_config(const ServoConfig& c, const std::string& where) {
  if (c.max_iterations < 1) throw Error("must be at least 1", where + ":max_iterations");
  for (const auto& [v, key] : {std::pair{c.coarse_probe_m, "coarse_probe_m"},
                               {c.fine_probe_m, "fine_probe_m"},
                               {c.max_step_m, "max_step_m"},
                               {c.fine_tolerance_m, "fine_tolerance_m"}})
    if (!(v > 0)) throw Error("must be positive (metres)", where + ":" + key);
  if (!(c.vertical_offset_m >= 0))
    throw Error("must be at least 0 (metres)", where + ":vertical_offset_m");
  if (c.target_focal_mm && !(*c.target_focal_mm > 0))
    throw Error("must be positive (millimetres)", where + ":target_focal_mm");
}

const char* to_string(ServoStatus status) {
  switch (status) {
    case ServoStatus::converged:
      return "converged";
    case ServoStatus::corner_lost:
      return "corner_lost";
    case ServoStatus::ratio_ill_conditioned:
      return "ratio_ill_conditioned";
    case ServoStatus::map_singular:
      return "map_singular";
    case ServoStatus::diverged:
      return "diverged";
    case ServoStatus::outside_workspace:
      return "outside_workspace";
    case ServoStatus::iteration_limit:
      return "iteration_limit";
    case ServoStatus::arm_timeout:
      return "arm_timeout";
  }
  return "?";
}

const char* to_string(ZoomFactorSource source) {
  return source == ZoomFactorSource::lens_model ? "lens_model" : "image_size";
}

const char* to_string(AfterZoom after_zoom) {
  return after_zoom == AfterZoom::k_only ? "k-only" : "reprobe";
}

std::optional<AfterZoom> after_zoom_from_string(const std::string& name) {
  if (name == "k-only") return AfterZoom::k_only;
  if (name == "reprobe") return AfterZoom::reprobe;
  return std::nullopt;
}

namespace {

using Jacobian43 = Eigen::Matrix<double, 4, 3>;

struct Sample {
  Eigen::Vector3d e;
  StereoMeasurement m;
};

Eigen::Vector4d reference_pixels(const StereoMeasurement& m) {
  return {m.reference.left_px.x(), m.reference.left_px.y(), m.reference.right_px.x(),
          m.reference.right_px.y()};
}

// Points of a measurement by id: −1 = F, −2 = T, then the auxiliary ids.
std::map<int, StereoPixel> by_id(const StereoMeasurement& m) {
  std::map<int, StereoPixel> out{{-1, m.reference}, {-2, m.target}};
  for (std::size_t i = 0; i < m.auxiliary.size(); ++i) out[m.auxiliary_ids[i]] = m.auxiliary[i];
  return out;
}

// Image-size zoom factor: ratio of all pairwise distances between points seen before and after
// (scene and head static), both images pooled. Translation of the principal point cancels.
std::optional<double> image_size_ratio(const StereoMeasurement& before,
                                       const StereoMeasurement& after) {
  const auto a = by_id(before), b = by_id(after);
  std::vector<int> common;
  for (const auto& [id, p] : a)
    if (b.count(id)) common.push_back(id);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < common.size(); ++i) {
    for (std::size_t j = i + 1; j < common.size(); ++j) {
      const StereoPixel &p0 = a.at(common[i]), &p1 = a.at(common[j]);
      const StereoPixel &q0 = b.at(common[i]), &q1 = b.at(common[j]);
      den += (p0.left_px - p1.left_px).norm() + (p0.right_px - p1.right_px).norm();
      num += (q0.left_px - q1.left_px).norm() + (q0.right_px - q1.right_px).norm();
    }
  }
  if (den < 20.0) return std::nullopt;  // too little spread to measure a scale
  return num / den;
}

class Run {
 public:
  Run(const ServoConfig& cfg, robot::Arm& arm, robot::ActiveStereoHead& head,
      StereoCornerSource& src)
      : cfg_(cfg), arm_(arm), head_(head), src_(src) {
    const robot::SensorSpec s = head.sensor();
    centres_ = {Eigen::Vector2d(s.centre_u_px(), s.centre_v_px()),
                Eigen::Vector2d(s.centre_u_px(), s.centre_v_px())};
    believed_focal_mm_ = head.focal_mm();
  }

  ServoResult go();

 private:
  bool fail(ServoStatus st, std::string why) {
    res_.status = st;
    res_.reason = std::move(why);
    return false;
  }
  // Auxiliary corners only when they are used: the common_fit ratio or a zoom (image-size k).
  std::optional<Sample> measure(int frames, bool auxiliary = false);
  bool move(const Eigen::Vector3d& d, bool hint = true);
  bool probe(double delta_m, int frames);
  bool probe_once(double delta_m, int frames);
  // A zoom change nobody asked for (an operator, a lens fault): rescale M and the tracking
  // Jacobian by the lens model's k (B Eq. 5) and tell the tracker. True if there was one.
  bool absorb_unexpected_zoom();
  bool fixate();
  bool zoom(double focal_mm, const Sample& before);
  void hint_reference(const Eigen::Vector3d& d) {
    if (!have_J_) return;
    const Eigen::Vector4d dq = J_ * d;
    ImageMotion l, r;
    l.shift_px = dq.head<2>();
    r.shift_px = dq.tail<2>();
    src_.expect_motion(PointGroup::reference, l, r);
  }

  const ServoConfig& cfg_;
  robot::Arm& arm_;
  robot::ActiveStereoHead& head_;
  StereoCornerSource& src_;
  ServoResult res_;
  ImageCentres centres_;
  std::optional<ImageRobotMap> map_;
  Jacobian43 J_ = Jacobian43::Zero();
  bool have_J_ = false;
  double believed_focal_mm_ = 0;  // the focal length M is valid for
};

bool Run::absorb_unexpected_zoom() {
  if (std::abs(head_.focal_mm() - believed_focal_mm_) <= 1e-9) return false;
  const double k = head_.focal_mm() / believed_focal_mm_;
  if (map_) map_->apply_zoom(k);
  J_ *= k;
  ImageMotion m;
  m.centre_px = centres_.left_px;
  m.scale = k;
  src_.expect_motion(PointGroup::all, m, m);
  believed_focal_mm_ = head_.focal_mm();
  ++res_.unexpected_zoom_changes;
  return true;
}

// A probe whose moves saw a zoom change has Δe from two focal lengths: redo it once.
bool Run::probe(double delta_m, int frames) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    absorb_unexpected_zoom();
    if (!probe_once(delta_m, frames)) return false;
    if (!absorb_unexpected_zoom()) return true;
  }
  return fail(ServoStatus::map_singular, "zoom kept changing during the probe moves; no map");
}

std::optional<Sample> Run::measure(int frames, bool auxiliary) {
  const PointSet points = auxiliary || cfg_.rsd.ratio == RatioMode::common_fit
                              ? PointSet::with_auxiliary
                              : PointSet::key;
  StereoMeasurement sum;
  int got = 0;
  for (int f = 0; f < frames; ++f) {
    MeasurementOutcome o;
    for (int attempt = 0; attempt <= cfg_.reacquire_attempts; ++attempt) {
      o = src_.measure(points);
      ++res_.measurements;
      if (o) break;
    }
    if (!o) {
      fail(ServoStatus::corner_lost, o.detail.empty() ? "corner lost" : o.detail);
      return std::nullopt;
    }
    if (got == 0) {
      sum = *o.value;
    } else {
      sum.reference.left_px += o.value->reference.left_px;
      sum.reference.right_px += o.value->reference.right_px;
      sum.target.left_px += o.value->target.left_px;
      sum.target.right_px += o.value->target.right_px;
    }
    ++got;
  }
  sum.reference.left_px /= got;
  sum.reference.right_px /= got;
  sum.target.left_px /= got;
  sum.target.right_px /= got;
  // Only static auxiliary points for the shared ratio (relative_disparity.hpp).
  std::vector<StereoPixel> static_aux;
  for (std::size_t i = 0; i < sum.auxiliary.size(); ++i)
    if (i >= sum.auxiliary_moving.size() || !sum.auxiliary_moving[i])
      static_aux.push_back(sum.auxiliary[i]);
  const Outcome<Eigen::Vector3d> e =
      pseudo_image_error(sum.target, sum.reference, static_aux, centres_, cfg_.rsd);
  if (!e) {
    fail(ServoStatus::ratio_ill_conditioned,
         "relative disparity ratio ill-conditioned (|v_r| too small)");
    return std::nullopt;
  }
  return Sample{*e.value, std::move(sum)};
}

bool Run::move(const Eigen::Vector3d& d, bool hint) {
  if (!d.allFinite()) return fail(ServoStatus::map_singular, "non-finite move");
  if (const auto refusal = arm_.move_by(d)) {
    return fail(ServoStatus::outside_workspace, refusal == robot::ArmRefusal::outside_workspace
                                                    ? "arm refused: target outside the workspace"
                                                    : "arm fault");
  }
  ++res_.moves;
  if (!arm_.wait_until_done(cfg_.settle_timeout_s))
    return fail(ServoStatus::arm_timeout, "arm did not settle");
  if (hint) hint_reference(d);
  return true;
}

// Three orthogonal moves (+z, +x, +y, cumulative) and the return move: four (d, Δe) pairs. The
// vertical move comes first, from where the loop stands: the final move is vertical, and only M's
// vertical column decides where it lands (d = M⁻¹ e with e ≈ M_path (0, 0, −h)), so that column is
// the secant next to the final path rather than one taken 20–30 mm away (+x, +y, +z measured on
// noise-free corners: Y error std 0.065 mm, mean 0.074 mm at every focal length).
bool Run::probe_once(double delta_m, int frames) {
  std::optional<Sample> prev = measure(frames);
  if (!prev) return false;
  std::vector<MapMove> moves;
  std::vector<Eigen::Vector4d> dq;
  const Eigen::Vector3d back = -delta_m * Eigen::Vector3d::Ones();
  Eigen::Vector4d cum = Eigen::Vector4d::Zero();  // observed pixel travel of F so far
  for (int i = 0; i < 4; ++i) {
    static constexpr int kAxisOrder[3] = {2, 0, 1};
    const Eigen::Vector3d d =
        i < 3 ? Eigen::Vector3d(delta_m * Eigen::Vector3d::Unit(kAxisOrder[i])) : back;
    if (!move(d, /*hint=*/i < 3)) return false;
    if (i == 3) {  // the return move undoes the observed travel
      ImageMotion l, r;
      l.shift_px = -cum.head<2>();
      r.shift_px = -cum.tail<2>();
      src_.expect_motion(PointGroup::reference, l, r);
    }
    std::optional<Sample> cur = measure(frames);
    if (!cur) return false;
    moves.push_back({d, cur->e - prev->e});
    dq.push_back(reference_pixels(cur->m) - reference_pixels(prev->m));
    cum += dq.back();
    prev = std::move(cur);
  }
  map_ = ImageRobotMap::from_moves(moves, cfg_.map);
  if (!map_)
    return fail(ServoStatus::map_singular,
                "image-to-robot map from the probe moves is near-singular");
  // Tracking Jacobian (least squares over the same moves).
  Eigen::Matrix3d DDt = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 4, 3> QDt = Eigen::Matrix<double, 4, 3>::Zero();
  for (std::size_t i = 0; i < moves.size(); ++i) {
    DDt += moves[i].d_base_m * moves[i].d_base_m.transpose();
    QDt += dq[i] * moves[i].d_base_m.transpose();
  }
  J_ = QDt * DDt.inverse();
  have_J_ = true;
  return true;
}

// Pan/tilt each camera so T lands on the image centre (v shifted by fixation_offset_px), by image
// feedback with the lens model's focal length (no calibration): Δpan = −atan(Δu·pitch/f).
bool Run::fixate() {
  const robot::SensorSpec s = head_.sensor();
  for (int it = 0; it < cfg_.fixation_iterations; ++it) {
    std::optional<Sample> smp = measure(1);
    if (!smp) return false;
    const double f_mm = head_.focal_mm();
    ImageMotion motion[2];
    for (int c = 0; c < 2; ++c) {
      const auto cam = c == 0 ? robot::HeadCamera::left : robot::HeadCamera::right;
      const Eigen::Vector2d q = c == 0 ? smp->m.target.left_px : smp->m.target.right_px;
      const double du = q.x() - s.centre_u_px();
      const double dv = q.y() - (s.centre_v_px() + cfg_.fixation_offset_px);
      robot::PanTilt pt = head_.pan_tilt(cam);
      pt.pan_rad -= std::atan(du * s.pixel_pitch_x_mm() / f_mm);
      pt.tilt_rad -= std::atan(dv * s.pixel_pitch_y_mm() / f_mm);
      head_.set_pan_tilt(cam, pt);
      motion[c].shift_px = Eigen::Vector2d(-du, -dv);
    }
    src_.expect_motion(PointGroup::all, motion[0], motion[1]);
  }
  return true;
}

bool Run::zoom(double focal_mm, const Sample& before) {
  ZoomRecord z;
  z.from_focal_mm = head_.focal_mm();
  head_.set_focal_mm(focal_mm);
  z.to_focal_mm = head_.focal_mm();
  believed_focal_mm_ = z.to_focal_mm;
  z.k_lens_model = z.to_focal_mm / z.from_focal_mm;
  ImageMotion m;
  m.centre_px = centres_.left_px;
  m.scale = z.k_lens_model;
  src_.expect_motion(PointGroup::all, m, m);
  std::optional<Sample> after = measure(cfg_.frames_fine, /*auxiliary=*/true);
  if (!after) return false;
  z.k_image_size = image_size_ratio(before.m, after->m);
  z.k_used = cfg_.zoom_source == ZoomFactorSource::image_size && z.k_image_size ? *z.k_image_size
                                                                                : z.k_lens_model;
  map_->apply_zoom(z.k_used);  // B Eq. 5: e′ = k M w
  J_ *= z.k_used;
  res_.zoom = z;
  return true;
}

ServoResult Run::go() {
  const Eigen::Vector3d w_final_goal(0, 0, -cfg_.vertical_offset_m);
  Eigen::Vector3d w_goal =
      cfg_.vertical_descent ? Eigen::Vector3d(2.0 * w_final_goal) : w_final_goal;
  if (!measure(cfg_.frames_coarse)) return res_;
  if (cfg_.initial_map) {
    map_ = ImageRobotMap(cfg_.initial_map->M, cfg_.map);
    J_ = cfg_.initial_map->J;
    have_J_ = true;
  } else if (!probe(cfg_.coarse_probe_m, cfg_.frames_coarse)) {
    return res_;
  }

  enum class Stage { approach, fine };
  Stage stage = Stage::approach;
  bool near_done = false;
  double best = std::numeric_limits<double>::infinity();
  int bad = 0, fine_iterations = 0;
  std::optional<Eigen::Vector3d> pending_d;  // last move, for the feedback update
  std::optional<Sample> prev;
  bool reprobed_for_conditioning = false;

  for (int iter = 0;; ++iter) {
    if (iter >= cfg_.max_iterations) {
      fail(ServoStatus::iteration_limit, "no convergence within max_iterations");
      break;
    }
    if (absorb_unexpected_zoom()) {
      pending_d.reset();
      prev.reset();
    }
    std::optional<Sample> s = measure(stage == Stage::fine ? cfg_.frames_fine : cfg_.frames_coarse);
    if (!s) break;
    // The zoom moved while measuring: this sample may mix two focal lengths. Drop it; the next
    // iteration rescales M and measures again.
    if (std::abs(head_.focal_mm() - believed_focal_mm_) > 1e-9) continue;
    if (pending_d && prev && pending_d->norm() >= cfg_.min_update_step_m) {
      map_->update({*pending_d, s->e - prev->e}, cfg_.update);
      if (have_J_) {
        const Eigen::Vector4d dq = reference_pixels(s->m) - reference_pixels(prev->m);
        J_ += (dq - J_ * *pending_d) * pending_d->transpose() / pending_d->squaredNorm();
      }
    }
    pending_d.reset();
    prev = s;
    std::optional<Eigen::Vector3d> w = map_->solve(s->e);
    if (!w) {
      if (reprobed_for_conditioning) {
        fail(ServoStatus::map_singular, "image-to-robot map near-singular (rcond below min_rcond)");
        break;
      }
      reprobed_for_conditioning = true;
      if (!(stage == Stage::fine ? probe(cfg_.fine_probe_m, cfg_.frames_fine)
                                 : probe(cfg_.coarse_probe_m, cfg_.frames_coarse)))
        break;
      prev.reset();
      continue;
    }
    Eigen::Vector3d d = *w - w_goal;
    const double r = d.norm();
    res_.residual_history_m.push_back(r);
    if (r < best) {
      best = r;
      bad = 0;
    } else if (r > cfg_.divergence_factor * best && r > 1e-3) {
      if (++bad >= cfg_.divergence_patience) {
        fail(ServoStatus::diverged, "residual grew for several iterations; stopped where it is");
        break;
      }
    }
    if (stage == Stage::approach) {
      if (!near_done && r < cfg_.zoom_distance_m) {
        near_done = true;
        if (cfg_.fixate && !fixate()) break;
        if (cfg_.target_focal_mm && *cfg_.target_focal_mm > head_.focal_mm() + 1e-9) {
          std::optional<Sample> before = measure(cfg_.frames_fine, /*auxiliary=*/true);
          if (!before || !zoom(*cfg_.target_focal_mm, *before)) break;
        }
        prev.reset();
        best = std::numeric_limits<double>::infinity();
        continue;
      }
      if (near_done && r < cfg_.fine_trigger_m && w_goal != w_final_goal) {
        // Descend the last h vertically; the next iteration's feedback update learns from it.
        w_goal = w_final_goal;
        best = std::numeric_limits<double>::infinity();
        ++res_.iterations;
        const Eigen::Vector3d descent = *w - w_goal;
        if (!move(descent)) break;
        pending_d = descent;
        continue;
      }
      if (near_done && r < cfg_.fine_trigger_m) {
        if (cfg_.after_zoom == AfterZoom::reprobe && !probe(cfg_.fine_probe_m, cfg_.frames_fine))
          break;
        stage = Stage::fine;
        prev.reset();
        continue;
      }
      if (r > cfg_.far_distance_m) d *= cfg_.far_gain;
      if (d.norm() > cfg_.max_step_m) d *= cfg_.max_step_m / d.norm();
    } else {
      if (r < cfg_.fine_tolerance_m || fine_iterations >= cfg_.max_fine_iterations) {
        if (r > cfg_.final_max_residual_m) {
          fail(ServoStatus::iteration_limit, "fine stage did not reach the final-move tolerance");
          break;
        }
        // Final one-shot move with visual feedback off (paper §4): d = M⁻¹ e removes the offset.
        res_.final_residual_m = r;
        res_.final_move_base_m = *w;
        if (!move(*w)) break;
        res_.status = ServoStatus::converged;
        res_.reason = "final move done";
        break;
      }
      ++fine_iterations;
    }
    ++res_.iterations;
    if (!move(d)) break;
    pending_d = d;
  }
  res_.M = map_ ? map_->M() : Eigen::Matrix3d::Zero();
  return res_;
}

}  // namespace

ServoResult ServoLoop::run(robot::Arm& arm, robot::ActiveStereoHead& head,
                           StereoCornerSource& corners) const {
  Run r(config_, arm, head, corners);
  return r.go();
}

}  // namespace stereoguide::handeye
