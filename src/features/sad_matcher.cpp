#include "stereoguide/features/sad_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "stereoguide/core/error.hpp"

namespace stereoguide::features {

namespace {

cv::Mat block(const cv::Mat& gray, const Eigen::Vector2d& q, int h) {
  cv::Mat out;
  // getRectSubPix's centre convention is pixel centres at integer coordinates, as ours.
  cv::getRectSubPix(gray, cv::Size(2 * h + 1, 2 * h + 1),
                    cv::Point2f(static_cast<float>(q.x()), static_cast<float>(q.y())), out, CV_32F);
  return out;
}

}  // namespace

std::optional<SadMatch> match_point_sad(const StereoRig& rig, const cv::Mat& left_gray,
                                        const cv::Mat& right_gray, const Eigen::Vector2d& q_left_px,
                                        const SadOptions& options) {
  SG_EXPECTS(left_gray.type() == CV_8UC1 && right_gray.type() == CV_8UC1);
  SG_EXPECTS(options.min_depth_m > 0 && options.max_depth_m > options.min_depth_m &&
             options.half_window_px >= 1);
  const int h = options.half_window_px;
  if (!rig.left.contains(q_left_px, h)) return std::nullopt;
  const auto ray = rig.left.unproject(q_left_px);
  if (!ray) return std::nullopt;
  const Eigen::Matrix3d R = rig.T_right_left.linear();
  const Eigen::Vector3d T = rig.T_right_left.translation();
  const Eigen::Vector3d a = R * (*ray);
  auto curve = [&](double w) -> std::optional<Eigen::Vector2d> {
    // p_right = R ray / w + T  ∝  R ray + w T  (same image point, w ≥ 0).
    const Eigen::Vector3d p = a + w * T;
    return rig.right.project_if_in_front(p);
  };
  const double w_lo = 1.0 / options.max_depth_m, w_hi = 1.0 / options.min_depth_m;
  // Sample w so that consecutive right pixels are about step_px apart (curve length estimate
  // from a fine pre-sampling).
  constexpr int kPre = 64;
  std::vector<double> ws{w_lo};
  {
    std::optional<Eigen::Vector2d> prev = curve(w_lo);
    for (int k = 1; k <= kPre; ++k) {
      const double w0 = w_lo + (w_hi - w_lo) * (k - 1) / kPre, w1 = w_lo + (w_hi - w_lo) * k / kPre;
      const auto cur = curve(w1);
      if (prev && cur) {
        const int n =
            std::max(1, static_cast<int>(std::ceil((*cur - *prev).norm() / options.step_px)));
        for (int s = 1; s <= n; ++s) ws.push_back(w0 + (w1 - w0) * s / n);
      } else {
        ws.push_back(w1);
      }
      prev = cur;
    }
  }
  const cv::Mat ref = block(left_gray, q_left_px, h);
  const double area = (2.0 * h + 1) * (2.0 * h + 1);
  std::vector<double> cost(ws.size(), -1);
  std::vector<Eigen::Vector2d> qs(ws.size());
  int best = -1;
  for (std::size_t k = 0; k < ws.size(); ++k) {
    const auto q = curve(ws[k]);
    if (!q || !rig.right.contains(*q, h)) continue;
    qs[k] = *q;
    cost[k] = cv::norm(ref, block(right_gray, *q, h), cv::NORM_L1) / area;
    if (best < 0 || cost[k] < cost[best]) best = static_cast<int>(k);
  }
  if (best < 0) return std::nullopt;
  double second = -1;
  for (std::size_t k = 0; k < ws.size(); ++k) {
    if (cost[k] < 0 || std::abs(static_cast<int>(k) - best) <= 2) continue;
    if (second < 0 || cost[k] < second) second = cost[k];
  }
  SadMatch m;
  m.cost = cost[best];
  m.cost_ratio = second > 0 ? cost[best] / second : 0.0;
  if (second >= 0 && m.cost_ratio > options.max_cost_ratio) return std::nullopt;
  const bool has_prev = best > 0 && cost[best - 1] >= 0;
  const bool has_next = best + 1 < static_cast<int>(ws.size()) && cost[best + 1] >= 0;
  double w = ws[best];
  if (has_prev && has_next) {
    // Parabola through (−1, c₋), (0, c₀), (1, c₊): minimum at δ = (c₋ − c₊) / (2 (c₋ − 2c₀ + c₊)).
    const double cm = cost[best - 1], c0 = cost[best], cp = cost[best + 1];
    const double den = cm - 2 * c0 + cp;
    const double delta = den > 1e-12 ? std::clamp(0.5 * (cm - cp) / den, -0.5, 0.5) : 0.0;
    w = delta >= 0 ? ws[best] + delta * (ws[best + 1] - ws[best])
                   : ws[best] + delta * (ws[best] - ws[best - 1]);
  } else {
    m.at_search_limit = true;
  }
  const auto q = curve(w);
  if (!q) return std::nullopt;
  m.q_right_px = *q;
  m.inverse_depth_per_m = w;
  return m;
}

}  // namespace stereoguide::features
