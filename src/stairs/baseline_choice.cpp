#include "stereoguide/stairs/baseline_choice.hpp"

#include <algorithm>
#include <cmath>

namespace stereoguide::stairs {

namespace {

constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace

std::vector<int> lines_through_vanishing_point(const StereoRig& rig, LazyRefinedLines& lines,
                                               int base_line, const features::RefinedLine& B,
                                               const StairOptions& options) {
  std::vector<int> out;
  const auto fa = floor_point_of_ideal_px(rig, B.start()),
             fb = floor_point_of_ideal_px(rig, B.end());
  if (!fa || !fb) return out;
  const Eigen::Vector3d D = *fb - *fa;
  const BrownCamera& cam = rig.left;
  const Eigen::Vector3d vp(cam.fx * D.x() + cam.cx * D.z(), cam.fy * D.y() + cam.cy * D.z(), D.z());
  const double family_tol_rad = options.family_angle_tol_deg / kRadToDeg;
  const double wide_tol_rad = options.perspective_angle_tol_deg / kRadToDeg;
  const double sin_vp_tol = std::sin(options.vanishing_point_tol_deg / kRadToDeg);
  const double base_theta_rad = lines.hough(base_line).theta_rad;
  for (int k = 0; k < lines.size(); ++k) {
    const double diff =
        features::line_angle_difference_rad(lines.hough(k).theta_rad, base_theta_rad);
    if (k == base_line || diff <= family_tol_rad || diff > wide_tol_rad) continue;
    if (!lines.refined(k)) continue;
    const auto& L = *lines.refined(k);
    // sin of the angle between the line and the direction from its centroid to the vanishing
    // point v (homogeneous): |n·v_xy − c·v_z| / |v_xy − q·v_z|.
    const Eigen::Vector2d w = vp.head<2>() - L.centroid * vp.z();
    if (w.norm() < 1e-12) continue;
    if (std::abs(L.normal.dot(vp.head<2>()) - L.offset_px * vp.z()) / w.norm() > sin_vp_tol)
      continue;
    out.push_back(k);
  }
  return out;
}

double mask_fraction_along(const RegionMask& mask, const BrownCamera& cam,
                           const features::RefinedLine& line, double offset_px) {
  int hit = 0, n = 0;
  const int samples = 24;
  for (int s = 1; s < samples; ++s) {
    const double t = line.t_min + (line.t_max - line.t_min) * s / samples;
    const Eigen::Vector2d q = to_distorted_px(cam, line.point_at(t) + offset_px * line.normal);
    const int u = static_cast<int>(std::lround(q.x())), v = static_cast<int>(std::lround(q.y()));
    if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
    ++n;
    const int x = u - mask.rect.x, y = v - mask.rect.y;
    hit += x >= 0 && y >= 0 && x < mask.mask.cols && y < mask.mask.rows &&
           mask.mask.at<unsigned char>(y, x) != 0;
  }
  return n ? static_cast<double>(hit) / n : 0.0;
}

LazyRefinedLines::LazyRefinedLines(const EdgeSet& edges,
                                   const std::vector<features::HoughLine>& lines,
                                   const features::RefineOptions& options)
    : edges_(edges),
      lines_(lines),
      options_(options),
      refined_(lines.size()),
      done_(lines.size(), 0) {}

const std::optional<features::RefinedLine>& LazyRefinedLines::refined(int k) {
  const auto i = static_cast<std::size_t>(k);
  if (!done_[i]) {
    refined_[i] =
        features::refine_line(edges_.points_ideal_px, lines_[i], options_, &edges_.gradients);
    done_[i] = 1;
  }
  return refined_[i];
}

std::vector<BaselineCandidate> baseline_candidates(const StereoRig& rig, LazyRefinedLines& lines,
                                                   const RegionMask& stair,
                                                   const StairOptions& options) {
  std::vector<BaselineCandidate> candidates;
  for (int k = 0; k < lines.size(); ++k) {
    // The refit moves a line by a fraction of a degree, so a Hough line steeper than ~66° cannot
    // pass the 60° test below: skip its refit.
    if (std::abs(std::sin(lines.hough(k).theta_rad)) < 0.4) continue;
    if (!lines.refined(k)) continue;
    const auto& L = *lines.refined(k);
    // Orient the normal downward in the image (toward larger v: the floor side below the baseline).
    const features::RefinedLine Lo = L.normal.y() < 0 ? reversed(L) : L;
    if (std::abs(Lo.normal.y()) < 0.5) continue;  // the baseline is not steeper than 60°
    const double above = mask_fraction_along(stair, rig.left, Lo, -options.side_probe_px);
    const double below = mask_fraction_along(stair, rig.left, Lo, options.side_probe_px);
    if (above < 0.7 || below > 0.3) continue;
    candidates.push_back(BaselineCandidate{k, Lo.length_px()});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const BaselineCandidate& a, const BaselineCandidate& b) {
                     return a.length_px > b.length_px;
                   });
  return candidates;
}

BaselineChoice with_riser_top(const StereoRig& rig, LazyRefinedLines& lines,
                              const BaselineCandidate& candidate, const RegionMask& stair,
                              const StairOptions& options) {
  BaselineChoice ch;
  ch.line = candidate.line;
  ch.baseline = *lines.refined(candidate.line);
  if (ch.baseline.direction.x() < 0) ch.baseline = reversed(ch.baseline);  // toward increasing u
  const features::RefinedLine& B = ch.baseline;
  double top_gap_px = 1e300;
  const Eigen::Vector2d down = B.normal.y() > 0 ? B.normal : Eigen::Vector2d(-B.normal);
  const double base_theta_rad = lines.hough(candidate.line).theta_rad;
  auto consider = [&](const features::RefinedLine& L) {
    const double gap = -down.dot(L.centroid - B.centroid);  // > 0: above the baseline
    if (gap < 2.0) return;
    const double a = mask_fraction_along(stair, rig.left, L, options.side_probe_px);
    const double b = mask_fraction_along(stair, rig.left, L, -options.side_probe_px);
    if (a < 0.7 || b < 0.7) return;
    // A riser top lies over its baseline; an edge of the stair beside it (another object's) is
    // none.
    const auto coverage = riser_top_coverage(rig, B, L);
    if (coverage && *coverage < options.min_riser_top_overlap) return;
    if (gap < top_gap_px) {
      top_gap_px = gap;
      ch.riser_top = L;
      ch.riser_top_coverage = coverage.value_or(0.0);  // unknown: no evidence of a top over it
    }
  };
  const double family_tol_rad = options.family_angle_tol_deg / kRadToDeg;
  for (int k = 0; k < lines.size(); ++k) {
    if (k == candidate.line || features::line_angle_difference_rad(lines.hough(k).theta_rad,
                                                                   base_theta_rad) > family_tol_rad)
      continue;
    if (!lines.refined(k)) continue;
    ch.family.push_back(segment_px(rig.left, *lines.refined(k)));
    consider(*lines.refined(k));
  }
  if (!ch.riser_top)
    for (int k : lines_through_vanishing_point(rig, lines, candidate.line, B, options))
      consider(*lines.refined(k));
  return ch;
}

Result<BaselineChoice> choose_baseline(const StereoRig& rig, const EdgeSet& edges,
                                       const std::vector<features::HoughLine>& lines,
                                       const RegionMask& stair, const StairOptions& options) {
  LazyRefinedLines refined(edges, lines, options.refine);
  const auto candidates = baseline_candidates(rig, refined, stair, options);
  if (candidates.empty())
    return Failure{FailureKind::not_found,
                   "no stair-coloured region with a straight lower edge on the floor"};
  // A stair's first riser top runs along its whole baseline. The bottom edge of a stair's side
  // face (seen more squarely than its front beyond ~45° of yaw) also has the stair above and the
  // floor below, but the edge above it, the first tread's side, covers one tread of it only:
  // prefer the longest candidate whose riser top covers its baseline; if none does (a riser top
  // broken by an occluder), the longest.
  std::optional<BaselineChoice> longest;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    BaselineChoice ch = with_riser_top(rig, refined, candidates[i], stair, options);
    if (ch.riser_top && ch.riser_top_coverage >= options.min_riser_top_coverage) return ch;
    if (i == 0) longest = std::move(ch);
  }
  return std::move(*longest);
}

}  // namespace stereoguide::stairs
