#pragma once
// Stage 5 of the stair stages (stairs/stair_detector.hpp; METHODS A5): of the Hough lines, the
// baseline (where the first riser meets the floor) and its riser top (the first riser's top edge).
//  - Baseline candidates: lines not steeper than 60° in the image with the stair (a mask of what is
//    stair, e.g. the colour blob) on ≥ 70 % of probes side_probe_px above and ≤ 30 % below.
//  - The riser top of a candidate: the nearest line above it, within family_angle_tol_deg of its
//    angle, with the stair on both sides, covering at least min_riser_top_overlap of the baseline
//    along the stair's width. (Not the baseline's greedy family: families seeded by their
//    strongest line split a stair seen at 30° yaw, whose edges converge by 4–5° in the image.) If
//    none is that close in angle (a near stair in strong perspective), lines up to
//    perspective_angle_tol_deg off that point at the vanishing point of the baseline's 3D
//    direction within vanishing_point_tol_deg.
//  - The baseline: the longest candidate whose riser top covers ≥ min_riser_top_coverage of it
//    (beyond ~45° of yaw a stair's side face has a longer bottom edge, but the edge above it covers
//    one tread only), or the longest candidate if none does.
// Lines are refined (TLS, features/line_fit.hpp) only when a test needs them.
#include <optional>
#include <vector>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/result.hpp"
#include "stereoguide/features/hough.hpp"
#include "stereoguide/features/line_fit.hpp"
#include "stereoguide/stairs/contrast_edges.hpp"
#include "stereoguide/stairs/stair_geometry.hpp"
#include "stereoguide/stairs/stair_options.hpp"

namespace stereoguide::stairs {

// What is stair: a CV_8U mask (non-zero) over the image rectangle `rect`.
struct RegionMask {
  cv::Mat mask;
  cv::Rect rect;
};

// Fraction of 23 samples along a line (ideal pixels), offset along its normal by offset_px, that
// fall on the mask. Samples outside the mask's rectangle count as off the mask when inside the
// image, and are skipped outside the image; 0 if every sample is outside the image.
double mask_fraction_along(const RegionMask& mask, const BrownCamera& cam,
                           const features::RefinedLine& line, double offset_px);

// The Hough lines with their TLS refits, each computed on first use.
class LazyRefinedLines {
 public:
  // Keeps references to `edges` and `lines`, which must outlive it.
  LazyRefinedLines(const EdgeSet& edges, const std::vector<features::HoughLine>& lines,
                   const features::RefineOptions& options);
  int size() const { return static_cast<int>(lines_.size()); }
  const features::HoughLine& hough(int k) const { return lines_[static_cast<std::size_t>(k)]; }
  // nullopt if the line has too little support (features::refine_line).
  const std::optional<features::RefinedLine>& refined(int k);

 private:
  const EdgeSet& edges_;
  const std::vector<features::HoughLine>& lines_;
  features::RefineOptions options_;
  std::vector<std::optional<features::RefinedLine>> refined_;
  std::vector<char> done_;
};

struct BaselineCandidate {
  int line = -1;  // index into the Hough lines
  double length_px = 0;
};

// Baseline candidates, longest first (equal lengths keep the Hough order).
std::vector<BaselineCandidate> baseline_candidates(const StereoRig& rig, LazyRefinedLines& lines,
                                                   const RegionMask& stair,
                                                   const StairOptions& options);

// Lines up to perspective_angle_tol_deg off the angle of line `base_line` (refined: B) but beyond
// family_angle_tol_deg that pass through the vanishing point of its 3D direction on the floor
// within vanishing_point_tol_deg, seen from their centroid: parallel to it in 3D. A near stair's
// edges converge faster than the family tolerance toward that point (1 m away, 15 cm up, 50° of
// yaw: ~5°). Precondition: rig.ground.
std::vector<int> lines_through_vanishing_point(const StereoRig& rig, LazyRefinedLines& lines,
                                               int base_line, const features::RefinedLine& B,
                                               const StairOptions& options);

struct BaselineChoice {
  int line = -1;
  features::RefinedLine baseline;  // direction toward increasing u
  std::optional<features::RefinedLine> riser_top;
  double riser_top_coverage = 0;      // 0 when unknown
  std::vector<LineSegmentPx> family;  // lines within family_angle_tol_deg of the baseline
};

// A candidate with its riser top (if any) and family. Precondition: rig.ground.
BaselineChoice with_riser_top(const StereoRig& rig, LazyRefinedLines& lines,
                              const BaselineCandidate& candidate, const RegionMask& stair,
                              const StairOptions& options);

// The baseline as described above, or a not_found failure ("no stair-coloured region with a
// straight lower edge on the floor") when no line is a baseline candidate.
Result<BaselineChoice> choose_baseline(const StereoRig& rig, const EdgeSet& edges,
                                       const std::vector<features::HoughLine>& lines,
                                       const RegionMask& stair, const StairOptions& options);

}  // namespace stereoguide::stairs
