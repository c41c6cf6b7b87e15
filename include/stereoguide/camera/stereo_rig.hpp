#pragma once
// A calibrated stereo pair (DESIGN.md "Conventions"; docs/conventions.md).
// The left camera is the reference frame. X_right = R X_left + T is OpenCV's stereoCalibrate
// convention, i.e. (R, T) is T_right_left.
#include <optional>

#include <Eigen/Geometry>

#include "stereoguide/camera/brown_camera.hpp"

namespace stereoguide {

// Floor plane in the left camera frame: n · X + d = 0 with |n| = 1 and n pointing from the floor
// toward the camera, so d is the left camera's height above the floor (metres).
struct GroundPlane {
  Eigen::Vector3d normal_left = Eigen::Vector3d::UnitY() * -1.0;
  double d_m = 0;

  double signed_distance_m(const Eigen::Vector3d& p_left) const { return normal_left.dot(p_left) + d_m; }
  double camera_height_m() const { return d_m; }
};

struct StereoRig {
  BrownCamera left;
  BrownCamera right;
  Eigen::Isometry3d T_right_left = Eigen::Isometry3d::Identity();
  std::optional<GroundPlane> ground;

  double baseline_m() const { return T_right_left.translation().norm(); }
  Eigen::Isometry3d T_left_right() const { return T_right_left.inverse(); }
  cv::Size image_size() const { return {left.width, left.height}; }
};

}  // namespace stereoguide
