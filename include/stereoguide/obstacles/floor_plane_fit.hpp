#pragma once
// The floor plane measured from one stereo pair (METHODS A3): corner-like points in the lower part
// of the left image, matched in the right image by ROI SAD along the epipolar curve, triangulated,
// and a plane fitted by RANSAC (3-point hypotheses, seeded) then refined by least squares on the
// inliers. Compared with the rig's own ground plane when it has one. Left camera frame, metres.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/result.hpp"

namespace stereoguide::obstacles {

struct FloorFitOptions {
  double image_fraction_below = 0.45;  // search the image rows below (1 − this)·height
  int max_points = 300;
  double inlier_m = 0.02;  // RANSAC inlier distance to the plane
  int ransac_iterations = 400;
  double min_depth_m = 0.3, max_depth_m = 15.0;
  std::uint64_t seed = 1;
};

struct FloorFit {
  GroundPlane plane;  // n toward the camera, d = camera height
  int matched_points = 0;
  int inliers = 0;
  double rms_m = 0;  // inlier distance RMS
  std::vector<Eigen::Vector3d> inlier_points_left_m;
  // Disagreement with the rig's plane (when it has one).
  std::optional<double> normal_angle_deg;
  std::optional<double> height_difference_m;  // fitted d − rig d
};

// Images BGR or grey, the rig's size. Expected failure (degenerate): too few points match, or no
// plane has enough inliers.
Result<FloorFit> estimate_floor_plane_from_stereo(const StereoRig& rig, const cv::Mat& left,
                                                  const cv::Mat& right,
                                                  const FloorFitOptions& options = {});

}  // namespace stereoguide::obstacles
