#include "stereoguide/stairs/stair_hough.hpp"

#include <algorithm>

#include "stereoguide/core/error.hpp"

namespace stereoguide::stairs {

std::vector<features::HoughLine> hough_stair_lines(const EdgeSet& edges,
                                                   const StairOptions& options) {
  const auto& pts = edges.points_ideal_px;
  SG_EXPECTS(!pts.empty());
  Eigen::Vector2d lo = pts[0], hi = pts[0];
  for (const auto& q : pts) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector2d centre = (0.5 * (lo + hi)).array().round();
  std::vector<Eigen::Vector2d> pts_c(pts.size());
  double rho_max = 1.0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    pts_c[k] = pts[k] - centre;
    rho_max = std::max(rho_max, pts_c[k].norm() + 2.0);
  }
  features::HoughAccumulator acc(rho_max, options.hough);
  constexpr double kRadToDeg = 180.0 / kPi;
  acc.vote(pts_c, edges.gradients, options.hough_gradient_window_deg / kRadToDeg);
  auto lines =
      options.peak_detector == PeakDetector::enhanced ? acc.peaks_enhanced() : acc.peaks_nms();
  for (auto& l : lines) l.rho_px += l.normal().dot(centre);
  return lines;
}

}  // namespace stereoguide::stairs
