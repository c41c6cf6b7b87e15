#pragma once
// SAD block matching of single points along the epipolar curve of a calibrated rig, inside a small
// region of interest (METHODS A5, paper A §III.F: no dense disparity). Works for any rig, rectified
// or not, with distortion: a left pixel q_l back-projects to the ray p(w) = ray_l / w (w = inverse
// depth); its right image is the curve q_r(w) = π_r(R ray_l / w + T) (distorted), sampled at about
// one right-image pixel per step between the depth limits. At each sample the left block around
// q_l is compared with the right block around q_r(w) (bilinear, axis-aligned blocks: valid while
// the rig is near-parallel so blocks do not rotate — true of stereo heads). The best sample is
// refined by a parabola through the costs at k−1, k, k+1 and the fractional index mapped back to
// the curve. Pixels: docs/conventions.md.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::features {

struct SadOptions {
  int half_window_px = 5;    // block (2h+1)²
  double min_depth_m = 0.3;  // search range along the left ray
  double max_depth_m = 30.0;
  double step_px = 1.0;  // curve sampling step in the right image
  // Reject when the best cost is not clearly below the best cost outside ±2 samples of it.
  double max_cost_ratio = 0.95;
};

struct SadMatch {
  Eigen::Vector2d q_right_px;  // sub-pixel, distorted right pixels
  double inverse_depth_per_m = 0;
  double cost = 0;               // mean absolute difference per pixel (grey levels)
  double cost_ratio = 0;         // best / second-best (outside the best's neighbourhood); < 1
  bool at_search_limit = false;  // best sample at an end of the range (sub-pixel not refined)
};

// Grey CV_8U images of the rig's size. nullopt when the ray cannot be undistorted, no sample of
// the curve lies inside the right image with its block, or the match is ambiguous.
std::optional<SadMatch> match_point_sad(const StereoRig& rig, const cv::Mat& left_gray,
                                        const cv::Mat& right_gray, const Eigen::Vector2d& q_left_px,
                                        const SadOptions& options = {});

}  // namespace stereoguide::features
