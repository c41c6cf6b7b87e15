#pragma once
// Does the stereo pair still fit the rig? (DESIGN.md: a measurement the images contradict carries
// `warnings`.) The floor constraint measures from the left image and the ground plane alone, so a
// left image shifted by 40 rows, or a rig whose right camera has turned, still gives a confident
// number. The right image is the witness: each of the stair's corners (distorted left pixels) is
// found in the right image by normalised cross-correlation over a 2-D window that spans its
// epipolar curve's stretch for the expected depths plus ±search_rows_px across it, and its
// distance from that curve is the epipolar error. A rig that fits its images puts the matches
// within a few tenths of a pixel of their curves; misaligned images or a drifted calibration put
// them rows away.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::stairs {

struct StereoConsistencyOptions {
  int half_window_px = 10;  // 21×21 patches: a corner and its two edges
  int search_rows_px = 48;  // across the epipolar curve, each way
  // Searched first: a fitting pair's match lies within it, so the wide search runs only for a
  // pair that does not fit (or a corner without a clear match near its curve).
  int narrow_rows_px = 6;
  double min_correlation = 0.8;  // a weaker best match is no evidence either way
  // Median epipolar error over the matched corners: above warn_px the JSON carries a warning,
  // above max_px (with at least two corners matched) the stair is not reported as found. The
  // rendered pairs of the tests, with their exact rig, give 0.05–0.3 px; a calibration whose
  // reprojection RMS is below 0.5 px stays below 1 px.
  double warn_px = 1.0;
  double max_px = 2.0;
};

struct CornerCheck {
  Eigen::Vector2d left_px;
  std::optional<Eigen::Vector2d> right_px;  // the 2-D match, none when below min_correlation
  std::optional<double> epipolar_error_px;  // its distance from the left point's epipolar curve
};

struct StereoConsistency {
  std::vector<CornerCheck> corners;
  std::optional<double> median_error_px;  // over the matched corners; none when none matched
  std::vector<std::string> warnings;      // for people: what disagrees and by how much
  bool contradicts = false;               // median beyond max_px on at least two corners
};

// Corners in distorted left pixels, each with its expected depth (left-frame z, from the floor
// constraint); the curve is searched for depths in [0.6, 1.6] × that. Images BGR CV_8UC3 of the
// rig's size.
StereoConsistency check_stereo_consistency(const StereoRig& rig, const cv::Mat& left_bgr,
                                           const cv::Mat& right_bgr,
                                           const std::vector<Eigen::Vector2d>& corners_px,
                                           const std::vector<double>& expected_depth_m,
                                           const StereoConsistencyOptions& options);

// Distance (px) from q_right to the right-image curve of the left pixel's ray over depths
// [min_depth_m, max_depth_m]; none when the ray or the curve does not project.
std::optional<double> epipolar_curve_distance_px(const StereoRig& rig,
                                                 const Eigen::Vector2d& q_left_px,
                                                 const Eigen::Vector2d& q_right_px,
                                                 double min_depth_m, double max_depth_m);

}  // namespace stereoguide::stairs
