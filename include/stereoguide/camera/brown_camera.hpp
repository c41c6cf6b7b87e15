#pragma once
// Pinhole camera with Brown–Conrady distortion, OpenCV's model (METHODS A1, paper A §III.A).
// Conventions: docs/conventions.md (camera frame x right, y down, z forward; pixel (0,0) is the
// centre of the top-left pixel).
//
//   p = (X, Y, Z) in the camera frame, Z > 0;  x = X/Z, y = Y/Z;  r² = x² + y²
//   radial  = (1 + k1 r² + k2 r⁴ + k3 r⁶) / (1 + k4 r² + k5 r⁴ + k6 r⁶)
//   x_d = x radial + 2 p1 x y + p2 (r² + 2x²)
//   y_d = y radial + p1 (r² + 2y²) + 2 p2 x y
//   q = (fx x_d + cx, fy y_d + cy)
//
// Coefficients are stored in OpenCV order (k1, k2, p1, p2, k3, k4, k5, k6); the paper's
// (k1, k2, k3, k4, k5) are OpenCV's (k1, k2, p1, p2, k3). With 4 or 5 coefficients the rational
// denominator is 1. The model is valid where the distortion map is monotonic in r (inside the
// image for any real lens); unproject() reports failure outside that domain instead of guessing.
#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>

namespace stereoguide {

// How many distortion coefficients a camera carries: OpenCV accepts 4, 5 or 8.
enum class DistortionModel { k4 = 4, k5 = 5, k8 = 8 };

struct BrownCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 8> dist{};  // k1 k2 p1 p2 k3 k4 k5 k6 — unused trailing entries are zero
  DistortionModel model = DistortionModel::k5;
  int width = 0, height = 0;

  // Number of intrinsic parameters in Jacobians w.r.t. parameters: fx fy cx cy then the
  // distortion coefficients in OpenCV order (4 + 4, 5 or 8 columns).
  int num_params() const { return 4 + static_cast<int>(model); }

  // Normalised undistorted → normalised distorted image coordinates. Only the first `model`
  // coefficients are used (with k4, entries 4..7 of `dist` are ignored; with k5, entries 5..7).
  // d_xd_d_xu: 2×2 Jacobian w.r.t. (x, y); d_xd_d_dist: 2×8, columns k1 k2 p1 p2 k3 k4 k5 k6
  // (OpenCV order), each the derivative as if that coefficient were part of the model; a k4/k5
  // camera uses the leading 4/5 columns.
  Eigen::Vector2d distort(const Eigen::Vector2d& xy_u, Eigen::Matrix2d* d_xd_d_xu = nullptr,
                          Eigen::Matrix<double, 2, 8>* d_xd_d_dist = nullptr) const;

  // Inverse of distort() by damped Newton iteration, down to the rounding floor (typically
  // |distort(x) - xy_d| ≈ 1e-16 normalised, ≈1e-13 px); accepted when below 1e-13·(1 + |xy_d|).
  // nullopt for non-finite input, no convergence, or a root outside the model's valid domain
  // (det ∂x_d/∂x_u ≤ 0 at the root, or the radial map not increasing from the centre out to it,
  // i.e. the root lies beyond the lens' fold).
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& xy_d) const;

  // Camera-frame point → pixel. Precondition: p_cam.z() > 0.
  // d_q_d_p: 2×3 w.r.t. the point; d_q_d_params: 2×num_params() (fx fy cx cy dist…).
  Eigen::Vector2d project(const Eigen::Vector3d& p_cam,
                          Eigen::Matrix<double, 2, 3>* d_q_d_p = nullptr,
                          Eigen::MatrixXd* d_q_d_params = nullptr) const;

  // project() that returns nullopt instead of requiring Z > 0.
  std::optional<Eigen::Vector2d> project_if_in_front(const Eigen::Vector3d& p_cam) const;

  // Pixel → ray direction (x, y, 1) in the camera frame; nullopt outside the valid domain.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& q_px) const;

  // Pixel → normalised distorted coordinates and back (no distortion involved).
  Eigen::Vector2d pixel_to_normalized(const Eigen::Vector2d& q_px) const {
    return {(q_px.x() - cx) / fx, (q_px.y() - cy) / fy};
  }
  Eigen::Vector2d normalized_to_pixel(const Eigen::Vector2d& xy) const {
    return {fx * xy.x() + cx, fy * xy.y() + cy};
  }

  bool has_distortion() const;
  bool contains(const Eigen::Vector2d& q_px, double margin_px = 0) const {
    return q_px.x() >= -0.5 + margin_px && q_px.y() >= -0.5 + margin_px &&
           q_px.x() <= width - 0.5 - margin_px && q_px.y() <= height - 0.5 - margin_px;
  }
  // Same camera with distortion removed (the ideal pinhole it rectifies to).
  BrownCamera without_distortion() const;
  // Focal lengths scaled by `zoom` about the principal point (k = f'/f, METHODS B2).
  BrownCamera zoomed(double zoom) const;

  // OpenCV interop: K (3×3 CV_64F), D (1×4, 1×5 or 1×8 CV_64F).
  cv::Mat camera_matrix() const;
  cv::Mat dist_coeffs() const;
  // Throws Error if K/D have the wrong shape or non-finite entries, K has skew or a non-positive
  // focal length (`where` names the source). D may have 4, 5, 8 coefficients, or OpenCV's 12/14
  // when the thin-prism/tilt terms beyond the 8th are zero (as stereoCalibrate returns with
  // CALIB_RATIONAL_MODEL); an empty D means no distortion (5 zeros).
  static BrownCamera from_opencv(const cv::Mat& K, const cv::Mat& D, cv::Size image_size,
                                 const std::string& where = {});
};

}  // namespace stereoguide
