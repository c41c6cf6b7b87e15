#include "stereoguide/ball/stereo_ball_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stereoguide/core/error.hpp"

namespace stereoguide::ball {
namespace {

double distance_to_polyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d a = line[i], ab = line[i + 1] - line[i];
    const double L2 = ab.squaredNorm();
    const double t = L2 > 0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  if (line.size() == 1) best = (line[0] - p).norm();
  return best;
}

bool same_blob(const BlobCandidate& a, const BlobCandidate& b) {
  return (a.center_px - b.center_px).norm() < 0.5 * std::max(a.radius_px, b.radius_px);
}

}  // namespace

const char* to_string(BallStatus s) {
  switch (s) {
    case BallStatus::found:
      return "found";
    case BallStatus::no_candidate:
      return "no_candidate";
    case BallStatus::no_stereo_match:
      return "no_stereo_match";
    case BallStatus::rejected_shape:
      return "rejected_shape";
    case BallStatus::rejected_gate:
      return "rejected_gate";
  }
  return "unknown";
}

StereoBallTracker::StereoBallTracker(StereoRig rig, BallTrackerOptions options)
    : rig_(std::move(rig)), options_(std::move(options)), filter_(options_.filter) {
  SG_EXPECTS(options_.min_depth_m > 0 && options_.max_depth_m > options_.min_depth_m);
}

void validate_tracker_options(const BallTrackerOptions& o, const std::string& where) {
  if (!(o.min_depth_m > 0 && o.max_depth_m > o.min_depth_m))
    throw Error("need 0 < min_depth_m < max_depth_m (got " + std::to_string(o.min_depth_m) + ", " +
                    std::to_string(o.max_depth_m) + ")",
                where + ":min_depth_m/max_depth_m");
  if (o.max_coast_frames < 0) throw Error("must be at least 0", where + ":max_coast_frames");
}

void StereoBallTracker::check_frame(const cv::Mat& left, const cv::Mat& right, double time_s,
                                    const std::string& where) const {
  struct Side {
    const cv::Mat& image;
    const BrownCamera& camera;
    const char* name;
  };
  for (const Side& s : {Side{left, rig_.left, ":left"}, Side{right, rig_.right, ":right"}}) {
    if (s.image.type() != CV_8UC3)
      throw Error("expected an 8-bit 3-channel BGR image", where + s.name);
    if (s.image.cols != s.camera.width || s.image.rows != s.camera.height)
      throw Error("image is " + std::to_string(s.image.cols) + "x" + std::to_string(s.image.rows) +
                      ", the rig's camera is " + std::to_string(s.camera.width) + "x" +
                      std::to_string(s.camera.height),
                  where + s.name);
  }
  if (!std::isfinite(time_s)) throw Error("the time must be finite", where + ":t");
  if (last_time_s_ && !(time_s > *last_time_s_))
    throw Error("t must increase from frame to frame (" + std::to_string(time_s) + " after " +
                    std::to_string(*last_time_s_) + "; reset() to start over)",
                where + ":t");
}

void StereoBallTracker::reset() {
  filter_.reset();
  track_radius_m_.reset();
  last_update_s_.reset();
  last_time_s_.reset();
  misses_ = 0;
}

std::optional<Eigen::Vector3d> StereoBallTracker::predict(double horizon_s) const {
  if (!filter_.initialised()) return std::nullopt;
  return filter_.predict_position(horizon_s);
}

std::vector<BlobCandidate> StereoBallTracker::match_right(const cv::Mat& right,
                                                          const BlobObservation& l) const {
  const auto ray = rig_.left.unproject(l.center_px);
  if (!ray) return {};
  // Depth interval: the whole working range, or the track's ±(3σ + radius) when tracking.
  double z_lo = options_.min_depth_m, z_hi = options_.max_depth_m;
  std::optional<double> z_pred;
  if (filter_.initialised()) {
    const Eigen::Vector3d p = filter_.position();
    const double s = 3.0 * std::sqrt(filter_.position_covariance().trace()) +
                     track_radius_m_.value_or(0.1) + 0.05;
    z_pred = p.z();
    z_lo = std::max(z_lo, p.z() - s);
    z_hi = std::min(z_hi, p.z() + s);
    if (z_hi <= z_lo) {
      z_lo = options_.min_depth_m;
      z_hi = options_.max_depth_m;
    }
  }
  // Epipolar curve: the left ray at depths uniform in 1/Z projected into the right camera.
  std::vector<Eigen::Vector2d> curve;
  constexpr int kSamples = 12;
  for (int i = 0; i <= kSamples; ++i) {
    const double inv = 1.0 / z_lo + (1.0 / z_hi - 1.0 / z_lo) * i / kSamples;
    const Eigen::Vector3d p_right = rig_.T_right_left * (*ray * (1.0 / inv));
    if (auto q = rig_.right.project_if_in_front(p_right)) curve.push_back(*q);
  }
  if (curve.empty()) return {};
  const double band = options_.epipolar_band_px + 0.2 * l.radius_px;
  const double margin = 1.5 * l.radius_px + band + 4;
  double u0 = curve[0].x(), u1 = u0, v0 = curve[0].y(), v1 = v0;
  for (const auto& q : curve) {
    u0 = std::min(u0, q.x()), u1 = std::max(u1, q.x());
    v0 = std::min(v0, q.y()), v1 = std::max(v1, q.y());
  }
  const cv::Rect roi(static_cast<int>(std::floor(u0 - margin)),
                     static_cast<int>(std::floor(v0 - margin)),
                     static_cast<int>(std::ceil(u1 - u0 + 2 * margin)),
                     static_cast<int>(std::ceil(v1 - v0 + 2 * margin)));
  auto candidates = find_blobs(options_.color, right, roi, options_.blobs);
  struct Scored {
    BlobCandidate c;
    double score;
  };
  std::vector<Scored> ok;
  for (const auto& c : candidates) {
    const double d = distance_to_polyline(c.center_px, curve);
    const double ratio = c.radius_px / l.radius_px;
    if (d > band + 0.5 * std::abs(c.radius_px - l.radius_px) + 1.0 || ratio < 0.6 || ratio > 1.6)
      continue;
    double score = d;
    if (z_pred) {  // prefer the predicted disparity
      const Eigen::Vector3d p_right = rig_.T_right_left * (*ray * *z_pred);
      if (auto q = rig_.right.project_if_in_front(p_right))
        score += 0.2 * (c.center_px - *q).norm();
    }
    ok.push_back({c, score});
  }
  std::sort(ok.begin(), ok.end(),
            [](const Scored& a, const Scored& b) { return a.score < b.score; });
  std::vector<BlobCandidate> out;
  out.reserve(ok.size());
  for (const auto& s : ok) out.push_back(s.c);
  return out;
}

StereoBallTracker::Attempt StereoBallTracker::evaluate(const cv::Mat& left, const cv::Mat& right,
                                                       const BlobCandidate& seed,
                                                       double time_s) const {
  const auto l = refine_blob(options_.color, left, seed.center_px, seed.radius_px, options_.edges);
  if (!l || l->coverage < options_.min_coverage) return {BallStatus::rejected_shape, std::nullopt};
  // Right candidates best first. A second red ball at the same height lies on the same epipolar
  // band and can come first: its sphere fit fails, so the next ones are tried.
  std::optional<BlobObservation> r;
  std::optional<SphereEstimate> sphere;
  BallStatus failure = BallStatus::no_stereo_match;
  int fits = 0;
  for (const auto& c : match_right(right, *l)) {
    auto obs = refine_blob(options_.color, right, c.center_px, c.radius_px, options_.edges);
    if (!obs || obs->coverage < options_.min_coverage) continue;
    auto s = fit_sphere_stereo(rig_, l->edge_px, obs->edge_px, options_.sphere);
    if (s && s->rms_px <= options_.max_fit_rms_px && s->radius_m >= options_.min_radius_m &&
        s->radius_m <= options_.max_radius_m && s->center_left.z() >= options_.min_depth_m &&
        s->center_left.z() <= options_.max_depth_m) {
      r = std::move(obs);
      sphere = std::move(s);
      break;
    }
    failure = BallStatus::rejected_shape;
    if (++fits >= options_.max_right_fits) break;
  }
  if (!sphere) return {failure, std::nullopt};
  BallMeasurement m{*l, *r, *sphere, rig_.left.project(sphere->center_left)};
  double d2 = 0;
  if (filter_.initialised()) {
    if (track_radius_m_ && std::abs(sphere->radius_m - *track_radius_m_) >
                               options_.radius_gate_ratio * *track_radius_m_)
      return {BallStatus::rejected_gate, std::nullopt};
    d2 = filter_.mahalanobis2(sphere->center_left, sphere->covariance_left);
    if (d2 > filter_.options().gate_chi2) {
      const double elapsed = last_update_s_ ? time_s - *last_update_s_ : 0.0;
      if (!filter_.manoeuvre_gate(sphere->center_left, sphere->covariance_left, elapsed))
        return {BallStatus::rejected_gate, std::nullopt, d2};
      return {BallStatus::found, m, d2, true};
    }
  }
  return {BallStatus::found, m, d2, false};
}

BallFrame StereoBallTracker::process(const cv::Mat& left, const cv::Mat& right, double time_s) {
  return process_impl(left, right, time_s, nullptr);
}

BallFrame StereoBallTracker::process(const cv::Mat& left, const cv::Mat& right, double time_s,
                                     const Eigen::Isometry3d& T_current_previous) {
  return process_impl(left, right, time_s, &T_current_previous);
}

BallFrame StereoBallTracker::process_impl(const cv::Mat& left, const cv::Mat& right, double time_s,
                                          const Eigen::Isometry3d* T_current_previous) {
  SG_EXPECTS(left.type() == CV_8UC3 && right.type() == CV_8UC3);
  SG_EXPECTS(left.cols == rig_.left.width && left.rows == rig_.left.height &&
             right.cols == rig_.right.width && right.rows == rig_.right.height);
  BallFrame out;
  out.frame = frame_++;
  out.time_s = time_s;
  if (filter_.initialised() && T_current_previous) filter_.transform_frame(*T_current_previous);
  if (filter_.initialised() && last_time_s_) filter_.predict(std::max(0.0, time_s - *last_time_s_));
  last_time_s_ = time_s;

  BallStatus worst = BallStatus::no_candidate;  // the most informative failure seen
  auto note = [&worst](BallStatus s) {
    if (static_cast<int>(s) > static_cast<int>(worst)) worst = s;
  };
  std::optional<Attempt> accepted;
  std::optional<BlobCandidate> tracked;

  // 1. CamShift from the predicted window.
  if (filter_.initialised() && track_radius_m_) {
    const Eigen::Vector3d p = filter_.position();
    if (p.z() > options_.min_depth_m) {
      const Eigen::Vector2d q = rig_.left.project(p);
      const double r_px = rig_.left.fx * *track_radius_m_ / p.z();
      const double sigma_px =
          rig_.left.fx * std::sqrt(filter_.position_covariance().trace()) / p.z();
      const double half = r_px + std::max({0.5 * r_px, 3.0 * sigma_px, 4.0});
      const cv::Rect window(
          static_cast<int>(std::lround(q.x() - half)), static_cast<int>(std::lround(q.y() - half)),
          static_cast<int>(std::lround(2 * half)), static_cast<int>(std::lround(2 * half)));
      tracked = camshift_step(options_.color, left, window, options_.blobs);
      if (tracked) {
        Attempt a = evaluate(left, right, *tracked, time_s);
        if (a.status == BallStatus::found)
          accepted = std::move(a);
        else
          note(a.status);
      }
    }
  }
  // 2. Re-detection over the whole image.
  if (!accepted) {
    out.redetected = true;
    const auto candidates =
        find_blobs(options_.color, left, cv::Rect(0, 0, left.cols, left.rows), options_.blobs);
    for (const auto& c : candidates) {
      if (tracked && same_blob(c, *tracked)) continue;
      Attempt a = evaluate(left, right, c, time_s);
      if (a.status != BallStatus::found) {
        note(a.status);
        continue;
      }
      if (!accepted || a.mahalanobis2 < accepted->mahalanobis2) accepted = std::move(a);
      if (!filter_.initialised()) break;  // no track: the largest valid sphere
    }
  }

  if (!accepted) {
    out.status = worst;
    if (filter_.initialised()) {
      if (++misses_ > options_.max_coast_frames) {
        reset();
      } else {
        out.predicted_position_left = filter_.position();
      }
    }
    return out;
  }
  const BallMeasurement& m = *accepted->measurement;
  if (!filter_.initialised()) {
    filter_.initialise(m.sphere.center_left, m.sphere.covariance_left);
    track_radius_m_ = m.sphere.radius_m;
    out.track_started = true;
  } else {
    if (accepted->manoeuvre)
      filter_.gate_or_manoeuvre(m.sphere.center_left, m.sphere.covariance_left,
                                last_update_s_ ? time_s - *last_update_s_ : 0.0);
    filter_.update(m.sphere.center_left, m.sphere.covariance_left);
    track_radius_m_ = 0.8 * *track_radius_m_ + 0.2 * m.sphere.radius_m;
  }
  misses_ = 0;
  last_update_s_ = time_s;
  if (options_.learn_hue_histogram_bins && options_.color.kind() == ColorModelKind::hsv_range) {
    if (auto learnt = ColorModel::learn_hue_histogram_from_disc(
            left, cv::Point2d(m.left.center_px.x(), m.left.center_px.y()), m.left.radius_px,
            *options_.learn_hue_histogram_bins, options_.color.range()))
      options_.color = *learnt;
  }
  out.status = BallStatus::found;
  out.measurement = m;
  out.filtered_position_left = filter_.position();
  out.velocity_left_mps = filter_.velocity();
  return out;
}

}  // namespace stereoguide::ball
