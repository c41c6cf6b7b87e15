#include "stereoguide/geometry/opencv_pose.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "stereoguide/core/error.hpp"

namespace stereoguide {

Eigen::Isometry3d isometry_from_opencv(const cv::Mat& rotation, const cv::Mat& translation) {
  SG_EXPECTS((rotation.rows == 3 && rotation.cols == 3) || rotation.total() == 3);
  SG_EXPECTS(translation.total() == 3);
  cv::Mat R = rotation;
  if (rotation.total() == 3) cv::Rodrigues(rotation, R);
  Eigen::Matrix3d R_e;
  Eigen::Vector3d t_e;
  cv::cv2eigen(R, R_e);
  cv::cv2eigen(translation.reshape(1, 3), t_e);  // 1×3 or 3×1, one channel or three
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_e;
  T.translation() = t_e;
  return T;
}

OpenCvPose opencv_from_isometry(const Eigen::Isometry3d& T) {
  OpenCvPose pose;
  cv::eigen2cv(Eigen::Matrix3d(T.linear()), pose.R);
  cv::eigen2cv(Eigen::Vector3d(T.translation()), pose.t);
  // eigen2cv may wrap a temporary's buffer in some OpenCV versions: own the data.
  pose.R = pose.R.clone();
  pose.t = pose.t.clone();
  return pose;
}

}  // namespace stereoguide
