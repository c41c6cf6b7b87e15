#pragma once
// Stair detection and measurement (METHODS A3–A5, paper A §III.C–F), as named stages:
//  1. colour candidate: the largest blob of the stair's HSV range (stairs/colour_candidate.hpp);
//  2. off-plane check: the blob must stand off the floor plane (stairs/off_plane_check.hpp);
//  3. contrast edges: Gaussian + Canny on the colour-contrast image of the blob's region, sub-pixel
//     points undistorted to ideal left pixels (stairs/contrast_edges.hpp);
//  4. Hough: the standard transform with the enhanced peak detector (stairs/stair_hough.hpp);
//  5. baseline choice: the baseline (where the first riser meets the floor) and its riser top, the
//     nearest parallel line above it (stairs/baseline_choice.hpp);
//  6. floor-constraint estimate: rays of the refined baseline ∩ ground plane, the riser top cut
//     with the vertical riser plane (stairs/floor_constraint_estimate.hpp);
//  7. triangulated estimate: the baseline's end points matched in the right image by ROI SAD and
//     triangulated (stairs/triangulated_estimate.hpp);
//  8. combination: the inverse-variance mean of the two with its 1σ
//     (stairs/combined_estimate.hpp);
//  9. stereo consistency: the corners found in the right image must lie on their epipolar
//     curves, else a warning, or no stair when they lie far off (stairs/stereo_consistency.hpp).
// Frames and pixels: docs/conventions.md. Metres and degrees in the names.
#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/stairs/stair_estimate.hpp"
#include "stereoguide/stairs/stair_geometry.hpp"
#include "stereoguide/stairs/stair_options.hpp"
#include "stereoguide/stairs/stair_overlay.hpp"

namespace stereoguide::stairs {

struct StairTiming {
  double colour_ms = 0, off_plane_ms = 0, edges_ms = 0, hough_ms = 0, lines_ms = 0, matching_ms = 0,
         total_ms = 0;
};

struct StairObservation {
  bool found = false;
  std::string reason;      // why not found (empty when found)
  bool partial = false;    // baseline touches the image border: only what is measurable
  StairEstimate combined;  // the reported values (DESIGN.md `stairs` keys)
  StairUncertainty uncertainty;
  std::optional<StairEstimate> floor_constraint;
  std::optional<StairEstimate> triangulation;
  StairUncertainty floor_constraint_sigma, triangulation_sigma;
  // Image evidence, distorted left pixels.
  cv::Rect candidate_px;
  std::vector<LineSegmentPx>
      family_lines_px;  // lines near-parallel to the baseline (riser-top candidates)
  std::optional<LineSegmentPx> baseline_px;
  std::optional<LineSegmentPx> riser_top_px;
  std::array<std::optional<Eigen::Vector2d>, 2> endpoints_right_px;
  int hough_lines = 0;
  // Median distance of the corners' right-image matches from their epipolar curves (px); none
  // when no corner matched. Warnings for people when the images contradict the rig.
  std::optional<double> epipolar_error_px;
  std::vector<std::string> warnings;
  StairTiming timing;
};

// Throws Error if the rig has no ground plane (with how to add one) or the images do not have the
// rig's size. Images BGR CV_8UC3.
StairObservation detect_stairs(const StereoRig& rig, const cv::Mat& left_bgr,
                               const cv::Mat& right_bgr, const StairOptions& options = {});

}  // namespace stereoguide::stairs
