#include "stereoguide/stairs/triangulated_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "stereoguide/features/sad_matcher.hpp"
#include "stereoguide/stairs/stair_geometry.hpp"

namespace stereoguide::stairs {

namespace {

// Converts bgr's pixels in [u_lo, u_hi] × [v_lo, v_hi] plus a 4 px margin (clipped) to grey in
// the same pixels of `grey`. Clamped as doubles first: a projection far outside the image must
// not overflow the int.
void convert_grey_rect(const cv::Mat& bgr, cv::Mat& grey, double u_lo, double u_hi, double v_lo,
                       double v_hi) {
  const double pad = 4;
  auto bound = [](double x, int n) {
    return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(n)));
  };
  const int a = bound(std::floor(v_lo) - pad, bgr.rows),
            b = bound(std::ceil(v_hi) + pad + 1, bgr.rows);
  const int c = bound(std::floor(u_lo) - pad, bgr.cols),
            d = bound(std::ceil(u_hi) + pad + 1, bgr.cols);
  if (b > a && d > c) {
    const cv::Rect r(c, a, d - c, b - a);
    cv::Mat dst = grey(r);
    cv::cvtColor(bgr(r), dst, cv::COLOR_BGR2GRAY);
  }
}

// The SAD options for a left point's search: depths bracketing its expected depth z_m (a small
// stretch of the epipolar curve). Converts the grey pixels both blocks read: around the left
// point, and the right curve's box between the depth limits (u and v are monotonic in depth for a
// near-parallel rig; sampled at a few depths for the distortion's bend; whole rows if a sample
// does not project, as the box would not be known to hold the curve).
features::SadOptions sad_search(const StereoRig& rig, const cv::Mat& left_bgr,
                                const cv::Mat& right_bgr, cv::Mat& left_grey, cv::Mat& right_grey,
                                const Eigen::Vector2d& q_px, double z_m,
                                const StairOptions& options) {
  features::SadOptions so = options.sad;
  so.min_depth_m = std::max(so.min_depth_m, 0.6 * z_m);
  so.max_depth_m = std::min(so.max_depth_m, 1.6 * z_m);
  const double h = so.half_window_px + 1;
  convert_grey_rect(left_bgr, left_grey, q_px.x() - h, q_px.x() + h, q_px.y() - h, q_px.y() + h);
  if (so.max_depth_m <= so.min_depth_m) return so;
  const auto ray = rig.left.unproject(q_px);
  if (!ray) return so;
  double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
  bool all_projected = true;
  for (int k = 0; k <= 8; ++k) {
    const double depth = so.min_depth_m + (so.max_depth_m - so.min_depth_m) * k / 8.0;
    if (const auto q =
            rig.right.project_if_in_front(rig.T_right_left * (*ray * (depth / ray->z())))) {
      u_lo = std::min(u_lo, q->x());
      u_hi = std::max(u_hi, q->x());
      v_lo = std::min(v_lo, q->y());
      v_hi = std::max(v_hi, q->y());
    } else {
      all_projected = false;
    }
  }
  if (!all_projected) {
    u_lo = 0;
    u_hi = right_bgr.cols;
  }
  if (v_hi >= v_lo)
    convert_grey_rect(right_bgr, right_grey, u_lo - h, u_hi + h, v_lo - h, v_hi + h);
  return so;
}

// The triangulated point with its right pixel moved by matching_sigma_px along u.
std::optional<StereoPoint> with_shifted_match(const StereoRig& rig, const Eigen::Vector2d& q_left,
                                              Eigen::Vector2d q_right,
                                              const StairOptions& options) {
  q_right.x() += options.matching_sigma_px;
  return triangulate_linear(rig, q_left, q_right);
}

}  // namespace

EndpointMatches match_baseline_ends(const StereoRig& rig, const cv::Mat& left_bgr,
                                    const cv::Mat& right_bgr,
                                    const std::array<Eigen::Vector2d, 2>& ends_px,
                                    const std::array<double, 2>& expected_depth_m,
                                    const StairOptions& options) {
  // Full-size grey images, zero except where the blocks are read.
  cv::Mat left_grey = cv::Mat::zeros(left_bgr.size(), CV_8U);
  cv::Mat right_grey = cv::Mat::zeros(right_bgr.size(), CV_8U);
  EndpointMatches out;
  for (int e = 0; e < 2; ++e) {
    const features::SadOptions so = sad_search(rig, left_bgr, right_bgr, left_grey, right_grey,
                                               ends_px[e], expected_depth_m[e], options);
    if (so.max_depth_m <= so.min_depth_m) continue;
    const auto m = features::match_point_sad(rig, left_grey, right_grey, ends_px[e], so);
    if (!m || m->at_search_limit) continue;
    const auto t = triangulate_linear(rig, ends_px[e], m->q_right_px);
    if (!t) continue;
    out[e] = EndpointMatch{m->q_right_px, *t};
  }
  return out;
}

std::optional<Failure<>> baseline_off_floor(const StereoRig& rig, const EndpointMatches& matches,
                                            const std::array<Eigen::Vector2d, 2>& ends_px,
                                            const StairOptions& options) {
  if (!matches[0] || !matches[1]) return std::nullopt;
  double off_mm[2];
  bool off_floor = true;
  for (int e = 0; e < 2; ++e) {
    const double h = rig.ground->signed_distance_m(matches[e]->point.p_left);
    const auto t2 = with_shifted_match(rig, ends_px[e], matches[e]->q_right_px, options);
    const double sigma_h = t2 ? std::abs(rig.ground->signed_distance_m(t2->p_left) - h) : 1e300;
    off_floor = off_floor && std::abs(h) > std::max(options.max_baseline_height_m, 5 * sigma_h);
    off_mm[e] = h * 1000;
  }
  if (!off_floor) return std::nullopt;
  std::string why = "the baseline's end points triangulate ";
  why += std::to_string(std::lround(off_mm[0]));
  why += " mm and ";
  why += std::to_string(std::lround(off_mm[1]));
  why +=
      " mm from the floor plane: not where a stair meets the floor (or the rig's ground_plane is "
      "wrong)";
  return Failure{FailureKind::rejected, why};
}

std::optional<MethodEstimate> estimate_triangulated(
    const StereoRig& rig, const EndpointMatches& matches,
    const std::array<Eigen::Vector2d, 2>& ends_px,
    const std::optional<features::RefinedLine>& riser_top, const StairOptions& options) {
  if (!matches[0] || !matches[1]) return std::nullopt;
  for (const auto& m : matches)
    if (!(std::abs(rig.ground->signed_distance_m(m->point.p_left)) < options.max_baseline_height_m))
      return std::nullopt;
  MethodEstimate out;
  StairEstimate& te = out.estimate;
  te.endpoints_left_m = {matches[0]->point.p_left, matches[1]->point.p_left};
  // Distance and yaw of the triangulated end points projected on the floor.
  const auto tm = measure_floor_line(*rig.ground, te.endpoints_left_m[0], te.endpoints_left_m[1]);
  te.distance_m = tm.distance_m;
  te.yaw_deg = tm.yaw_deg;
  if (riser_top)
    te.step_height_m =
        height_on_riser(rig, te.endpoints_left_m[0], te.endpoints_left_m[1], *riser_top);
  // 1σ: each right match moved by matching_sigma_px along u, effects added in quadrature.
  double vd = 0, vy = 0, vh = 0;
  for (int e = 0; e < 2; ++e) {
    const auto t2 = with_shifted_match(rig, ends_px[e], matches[e]->q_right_px, options);
    if (!t2) continue;
    auto pts2 = te.endpoints_left_m;
    pts2[e] = t2->p_left;
    const auto m2 = measure_floor_line(*rig.ground, pts2[0], pts2[1]);
    vd += std::pow(m2.distance_m - tm.distance_m, 2);
    vy += std::pow(m2.yaw_deg - tm.yaw_deg, 2);
    if (te.step_height_m)
      if (const auto h2 = height_on_riser(rig, pts2[0], pts2[1], *riser_top))
        vh += std::pow(*h2 - *te.step_height_m, 2);
  }
  // The height also cuts the riser plane with the riser top, whose error the floor constraint
  // shares (the combination treats the two as independent; the floor constraint's far smaller σ
  // dominates it, so the shared part is counted about once).
  if (te.step_height_m)
    for (const auto& T : perturbed_riser_tops(*riser_top, options))
      if (const auto h2 = height_on_riser(rig, te.endpoints_left_m[0], te.endpoints_left_m[1], T))
        vh += std::pow(*h2 - *te.step_height_m, 2);
  out.sigma.distance_m = std::sqrt(vd);
  out.sigma.yaw_deg = std::sqrt(vy);
  if (te.step_height_m) out.sigma.step_height_m = std::sqrt(vh);
  return out;
}

}  // namespace stereoguide::stairs
