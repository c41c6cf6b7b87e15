#include "stereoguide/stairs/stereo_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace stereoguide::stairs {

namespace {

constexpr int kCurveSamples = 48;  // uniform in inverse depth: even spacing along the curve

std::vector<Eigen::Vector2d> epipolar_curve(const StereoRig& rig, const Eigen::Vector3d& ray,
                                            double min_depth_m, double max_depth_m) {
  std::vector<Eigen::Vector2d> curve;
  const double a = 1.0 / max_depth_m, b = 1.0 / min_depth_m;
  for (int k = 0; k <= kCurveSamples; ++k) {
    const double depth = 1.0 / (a + (b - a) * k / kCurveSamples);
    if (const auto q = rig.right.project_if_in_front(rig.T_right_left * (ray * (depth / ray.z()))))
      curve.push_back(*q);
  }
  return curve;
}

double distance_to_polyline(const std::vector<Eigen::Vector2d>& curve, const Eigen::Vector2d& q) {
  double best = (curve.front() - q).norm();
  for (std::size_t i = 1; i < curve.size(); ++i) {
    const Eigen::Vector2d d = curve[i] - curve[i - 1];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((q - curve[i - 1]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (curve[i - 1] + t * d - q).norm());
  }
  return best;
}

// Vertex of the parabola through (−1, a), (0, b), (1, c), clamped to half a cell.
double parabola_peak(double a, double b, double c) {
  const double den = a - 2 * b + c;
  return den < 0 ? std::clamp(0.5 * (a - c) / den, -0.5, 0.5) : 0.0;
}

double median(std::vector<double> v) {
  const std::size_t n = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + n, v.end());
  if (v.size() % 2) return v[n];
  return 0.5 * (v[n] + *std::max_element(v.begin(), v.begin() + n));
}

cv::Mat grey(const cv::Mat& bgr, const cv::Rect& rect) {
  cv::Mat out;
  cv::cvtColor(bgr(rect), out, cv::COLOR_BGR2GRAY);
  return out;
}

// The 2-D NCC match of the left patch around q in the right window; none below min_correlation or
// when either patch is flat (no texture, no evidence). Only the patch and the window are converted
// to grey. `interior_rows`: the best match must not lie on the window's first or last row (a peak
// there may be the slope of one outside the window).
std::optional<Eigen::Vector2d> match_in_window(const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                               const Eigen::Vector2d& q, const cv::Rect& window,
                                               const StereoConsistencyOptions& o,
                                               bool interior_rows) {
  const int h = o.half_window_px;
  const cv::Rect patch(static_cast<int>(std::lround(q.x())) - h,
                       static_cast<int>(std::lround(q.y())) - h, 2 * h + 1, 2 * h + 1);
  if ((patch & cv::Rect(0, 0, left_bgr.cols, left_bgr.rows)) != patch) return std::nullopt;
  if (window.width < patch.width + 2 || window.height < patch.height + 2) return std::nullopt;
  const cv::Mat left_patch = grey(left_bgr, patch);
  cv::Scalar mean, stddev;
  cv::meanStdDev(left_patch, mean, stddev);
  if (stddev[0] < 2.0) return std::nullopt;
  cv::Mat score;
  cv::matchTemplate(grey(right_bgr, window), left_patch, score, cv::TM_CCOEFF_NORMED);
  double best;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  if (!(best >= o.min_correlation)) return std::nullopt;
  if (interior_rows && (at.y == 0 || at.y == score.rows - 1)) return std::nullopt;
  auto s = [&](int x, int y) {
    return static_cast<double>(
        score.at<float>(std::clamp(y, 0, score.rows - 1), std::clamp(x, 0, score.cols - 1)));
  };
  const double du = parabola_peak(s(at.x - 1, at.y), best, s(at.x + 1, at.y));
  const double dv = parabola_peak(s(at.x, at.y - 1), best, s(at.x, at.y + 1));
  // The patch was cut at the rounded pixel: the match is offset by the same fraction.
  return Eigen::Vector2d(window.x + at.x + h + du + (q.x() - std::lround(q.x())),
                         window.y + at.y + h + dv + (q.y() - std::lround(q.y())));
}

std::string format_px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

}  // namespace

std::optional<double> epipolar_curve_distance_px(const StereoRig& rig,
                                                 const Eigen::Vector2d& q_left_px,
                                                 const Eigen::Vector2d& q_right_px,
                                                 double min_depth_m, double max_depth_m) {
  const auto ray = rig.left.unproject(q_left_px);
  if (!ray || !(max_depth_m > min_depth_m) || !(min_depth_m > 0)) return std::nullopt;
  const auto curve = epipolar_curve(rig, *ray, min_depth_m, max_depth_m);
  if (curve.size() < 2) return std::nullopt;
  return distance_to_polyline(curve, q_right_px);
}

StereoConsistency check_stereo_consistency(const StereoRig& rig, const cv::Mat& left_bgr,
                                           const cv::Mat& right_bgr,
                                           const std::vector<Eigen::Vector2d>& corners_px,
                                           const std::vector<double>& expected_depth_m,
                                           const StereoConsistencyOptions& options) {
  StereoConsistency out;
  const int h = options.half_window_px;
  const cv::Rect image(0, 0, right_bgr.cols, right_bgr.rows);
  std::vector<double> errors;
  for (std::size_t i = 0; i < corners_px.size(); ++i) {
    CornerCheck check{.left_px = corners_px[i], .right_px = {}, .epipolar_error_px = {}};
    const double z = i < expected_depth_m.size() ? expected_depth_m[i] : 0.0;
    const auto ray = rig.left.unproject(corners_px[i]);
    if (ray && z > 0) {
      const auto curve = epipolar_curve(rig, *ray, 0.6 * z, 1.6 * z);
      if (curve.size() >= 2) {
        double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
        for (const auto& q : curve) {
          u_lo = std::min(u_lo, q.x()), u_hi = std::max(u_hi, q.x());
          v_lo = std::min(v_lo, q.y()), v_hi = std::max(v_hi, q.y());
        }
        const auto window = [&](int rows) {
          return cv::Rect(cv::Point(static_cast<int>(std::floor(u_lo)) - h - 2,
                                    static_cast<int>(std::floor(v_lo)) - h - rows),
                          cv::Point(static_cast<int>(std::ceil(u_hi)) + h + 3,
                                    static_cast<int>(std::ceil(v_hi)) + h + rows + 1)) &
                 image;
        };
        // A pair that fits its rig matches within a pixel of the curve: a narrow band first, and
        // the whole ±search_rows_px only when the band holds no clear peak inside it.
        check.right_px = match_in_window(left_bgr, right_bgr, corners_px[i],
                                         window(options.narrow_rows_px), options, true);
        if (!check.right_px)
          check.right_px = match_in_window(left_bgr, right_bgr, corners_px[i],
                                           window(options.search_rows_px), options, false);
        if (check.right_px) {
          check.epipolar_error_px = distance_to_polyline(curve, *check.right_px);
          errors.push_back(*check.epipolar_error_px);
        }
      }
    }
    out.corners.push_back(check);
  }
  if (errors.empty()) return out;
  out.median_error_px = median(errors);
  const double e = *out.median_error_px;
  if (e > options.warn_px) {
    out.contradicts = e > options.max_px && errors.size() >= 2;
    out.warnings.push_back(
        "the stereo pair does not fit the rig's epipolar geometry: the stair's corners matched in "
        "the right image lie " +
        format_px(e) + " px (median of " + std::to_string(errors.size()) +
        ") from their epipolar lines, where a rig that fits its images gives well under " +
        format_px(options.warn_px) +
        " px; the images are misaligned or the calibration no longer holds");
  }
  return out;
}

}  // namespace stereoguide::stairs
