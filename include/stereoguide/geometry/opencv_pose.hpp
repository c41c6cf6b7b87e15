#pragma once
// The one conversion between OpenCV's pose pair (a rotation as a 3×3 matrix or a Rodrigues
// vector, and a translation; what solvePnP, stereoCalibrate and calibrateHandEye give and take)
// and Eigen::Isometry3d. The frames are the caller's: OpenCV's (R, t) maps b → a, so the result
// is T_a_b in the naming of docs/conventions.md (e.g. solvePnP's (rvec, tvec) is T_camera_board).
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace stereoguide {

// `rotation`: 3×3 rotation matrix, or 3×1 / 1×3 Rodrigues vector; `translation`: 3 elements.
// Any floating-point depth. Precondition: those shapes (a programming error otherwise).
Eigen::Isometry3d isometry_from_opencv(const cv::Mat& rotation, const cv::Mat& translation);

// The inverse: fresh (unshared) CV_64F matrices, R 3×3 and t 3×1.
struct OpenCvPose {
  cv::Mat R;
  cv::Mat t;
};
OpenCvPose opencv_from_isometry(const Eigen::Isometry3d& T);

}  // namespace stereoguide
