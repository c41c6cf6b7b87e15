#include "stereoguide/camera/stereo_rectification.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "stereoguide/core/error.hpp"

namespace stereoguide {

namespace {

// ROS camera_calibration writes its matrices with 5 decimals, so a rectification read back is
// orthonormal only to ~1e-5; the recovered R is then made exactly orthonormal (nearest rotation).
constexpr double kRotationTolerance = 1e-4;

void require_rotation(const Eigen::Matrix3d& R, const std::string& where) {
  const double orthonormality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthonormality <= kRotationTolerance) ||
      !(std::abs(R.determinant() - 1) <= kRotationTolerance)) {
    std::ostringstream s;
    s << "rectification matrix is not a rotation (|R^T R - I| = " << orthonormality
      << ", det = " << R.determinant() << ")";
    throw Error(s.str(), where);
  }
}

}  // namespace

StereoRectification rectify_stereo_rig(const StereoRig& rig, const RectifyOptions& options,
                                       const std::string& where) {
  if (rig.left.width <= 0 || rig.left.height <= 0)
    throw Error(
        "rectification needs the image size; the rig has none (add image_width, "
        "image_height)",
        where);
  if (!(options.alpha >= 0 && options.alpha <= 1))
    throw Error("alpha must be in [0, 1], got " + std::to_string(options.alpha), where);
  cv::Mat R, T;
  const Eigen::Matrix3d R_e = rig.T_right_left.linear();
  const Eigen::Vector3d T_e = rig.T_right_left.translation();
  cv::eigen2cv(R_e, R);
  cv::eigen2cv(T_e, T);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(rig.left.camera_matrix(), rig.left.dist_coeffs(), rig.right.camera_matrix(),
                    rig.right.dist_coeffs(), rig.image_size(), R, T, R1, R2, P1, P2, Q,
                    cv::CALIB_ZERO_DISPARITY, options.alpha, rig.image_size());
  StereoRectification out;
  cv::cv2eigen(R1, out.R1);
  cv::cv2eigen(R2, out.R2);
  cv::cv2eigen(P1, out.P1);
  cv::cv2eigen(P2, out.P2);
  cv::cv2eigen(Q, out.Q);
  return out;
}

Eigen::Matrix4d disparity_to_depth(const Eigen::Matrix<double, 3, 4>& P1,
                                   const Eigen::Matrix<double, 3, 4>& P2) {
  const Eigen::Vector3d t = P2.leftCols<3>().inverse() * P2.col(3);
  const int idx = std::abs(t.x()) >= std::abs(t.y()) ? 0 : 1;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = 1;
  Q(0, 3) = -P1(0, 2);
  Q(1, 1) = 1;
  Q(1, 3) = -P1(1, 2);
  Q(2, 3) = P1(idx, idx);
  Q(3, 2) = -1 / t(idx);
  Q(3, 3) = (P1(idx, 2) - P2(idx, 2)) / t(idx);
  return Q;
}

Eigen::Isometry3d T_right_left_from_rectification(const StereoRectification& r,
                                                  const std::string& left_where,
                                                  const std::string& right_where) {
  require_rotation(r.R1, left_where + ":rectification_matrix");
  require_rotation(r.R2, right_where + ":rectification_matrix");
  if (r.P1.col(3).cwiseAbs().maxCoeff() != 0)
    throw Error("the left (reference) camera's projection must have a zero last column",
                left_where + ":projection_matrix");
  const Eigen::Matrix3d K2 = r.P2.leftCols<3>();
  if (!(std::abs(K2.determinant()) > 0))
    throw Error("projection matrix has a singular 3x3 part", right_where + ":projection_matrix");
  const Eigen::Vector3d t = K2.inverse() * r.P2.col(3);
  if (!(t.norm() > 1e-9))
    throw Error("the right camera's projection has no baseline (Tx = Ty = 0): not a stereo pair",
                right_where + ":projection_matrix");
  Eigen::Isometry3d T_right_left = Eigen::Isometry3d::Identity();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r.R2.transpose() * r.R1,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  T_right_left.linear() = svd.matrixU() * svd.matrixV().transpose();  // nearest rotation
  T_right_left.translation() = r.R2.transpose() * t;
  return T_right_left;
}

RectificationMaps rectification_maps(const StereoRig& rig, const StereoRectification& r) {
  cv::Mat R1, R2, P1, P2;
  cv::eigen2cv(r.R1, R1);
  cv::eigen2cv(r.R2, R2);
  cv::eigen2cv(r.P1, P1);
  cv::eigen2cv(r.P2, P2);
  RectificationMaps maps;
  cv::initUndistortRectifyMap(rig.left.camera_matrix(), rig.left.dist_coeffs(), R1, P1,
                              rig.image_size(), CV_32FC1, maps.left_x, maps.left_y);
  cv::initUndistortRectifyMap(rig.right.camera_matrix(), rig.right.dist_coeffs(), R2, P2,
                              rig.image_size(), CV_32FC1, maps.right_x, maps.right_y);
  return maps;
}

RectifiedImages rectify_images(const RectificationMaps& maps, const cv::Mat& left,
                               const cv::Mat& right, const std::string& where) {
  const auto size_text = [](cv::Size s) {
    return std::to_string(s.width) + "x" + std::to_string(s.height);
  };
  for (const cv::Mat* image : {&left, &right}) {
    if (image->size() != maps.left_x.size())
      throw Error("image size " + size_text(image->size()) + " differs from the rig's " +
                      size_text(maps.left_x.size()),
                  where);
  }
  RectifiedImages out;
  cv::remap(left, out.left, maps.left_x, maps.left_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(right, out.right, maps.right_x, maps.right_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

namespace {

std::optional<Eigen::Vector2d> rectified_pixel(const BrownCamera& camera, const Eigen::Matrix3d& R,
                                               const Eigen::Matrix<double, 3, 4>& P,
                                               const Eigen::Vector2d& q_px) {
  const std::optional<Eigen::Vector3d> ray = camera.unproject(q_px);
  if (!ray) return std::nullopt;
  const Eigen::Vector3d p = P.leftCols<3>() * (R * *ray);
  if (!(p.z() > 0)) return std::nullopt;
  return Eigen::Vector2d(p.x() / p.z(), p.y() / p.z());
}

}  // namespace

std::optional<Eigen::Vector2d> rectified_left_pixel(const StereoRig& rig,
                                                    const StereoRectification& r,
                                                    const Eigen::Vector2d& q_left_px) {
  return rectified_pixel(rig.left, r.R1, r.P1, q_left_px);
}

std::optional<Eigen::Vector2d> rectified_right_pixel(const StereoRig& rig,
                                                     const StereoRectification& r,
                                                     const Eigen::Vector2d& q_right_px) {
  return rectified_pixel(rig.right, r.R2, r.P2, q_right_px);
}

}  // namespace stereoguide
