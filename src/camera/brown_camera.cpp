#include "stereoguide/camera/brown_camera.hpp"

#include <cmath>
#include <string>

#include <Eigen/LU>

#include "stereoguide/core/error.hpp"

namespace stereoguide {

Eigen::Vector2d BrownCamera::distort(const Eigen::Vector2d& xy_u, Eigen::Matrix2d* d_xd_d_xu,
                                     Eigen::Matrix<double, 2, 8>* d_xd_d_dist) const {
  const double x = xy_u.x(), y = xy_u.y();
  const auto& [k1, k2, p1, p2, k3, k4, k5, k6] = dist;
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double num = 1 + k1 * r2 + k2 * r4 + k3 * r6;
  const double den = 1 + k4 * r2 + k5 * r4 + k6 * r6;
  const double radial = num / den;
  const Eigen::Vector2d xy_d(x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                             y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y);
  if (d_xd_d_xu) {
    const double d_num = k1 + 2 * k2 * r2 + 3 * k3 * r4;
    const double d_den = k4 + 2 * k5 * r2 + 3 * k6 * r4;
    const double d_radial_d_r2 = (d_num * den - num * d_den) / (den * den);
    *d_xd_d_xu << radial + 2 * x * x * d_radial_d_r2 + 2 * p1 * y + 6 * p2 * x,
        2 * x * y * d_radial_d_r2 + 2 * p1 * x + 2 * p2 * y,
        2 * x * y * d_radial_d_r2 + 2 * p1 * x + 2 * p2 * y,
        radial + 2 * y * y * d_radial_d_r2 + 6 * p1 * y + 2 * p2 * x;
  }
  if (d_xd_d_dist) {
    const double inv_den = 1 / den, num_den2 = num / (den * den);
    auto& J = *d_xd_d_dist;
    J.col(0) << x * r2 * inv_den, y * r2 * inv_den;           // k1
    J.col(1) << x * r4 * inv_den, y * r4 * inv_den;           // k2
    J.col(2) << 2 * x * y, r2 + 2 * y * y;                    // p1
    J.col(3) << r2 + 2 * x * x, 2 * x * y;                    // p2
    J.col(4) << x * r6 * inv_den, y * r6 * inv_den;           // k3
    J.col(5) << -x * r2 * num_den2, -y * r2 * num_den2;       // k4
    J.col(6) << -x * r4 * num_den2, -y * r4 * num_den2;       // k5
    J.col(7) << -x * r6 * num_den2, -y * r6 * num_den2;       // k6
  }
  return xy_d;
}

std::optional<Eigen::Vector2d> BrownCamera::undistort(const Eigen::Vector2d& xy_d) const {
  if (!xy_d.allFinite()) return std::nullopt;
  if (!has_distortion()) return xy_d;
  // Newton on distort(x) = xy_d from x0 = xy_d, halving the step whenever the residual grows
  // (strong barrel distortion near the corners overshoots otherwise). Quadratic convergence
  // reaches the rounding floor in a handful of iterations.
  Eigen::Vector2d x = xy_d;
  Eigen::Matrix2d J;
  Eigen::Vector2d f = distort(x, &J) - xy_d;
  double residual = f.norm();
  const double tolerance = 4e-16 * (1 + xy_d.norm());
  for (int iteration = 0; iteration < 60 && residual > tolerance; ++iteration) {
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12)) return std::nullopt;
    Eigen::Vector2d step = J.inverse() * f;
    double trial_residual = residual;
    Eigen::Vector2d trial, trial_f;
    Eigen::Matrix2d trial_J;
    for (int halving = 0; halving < 30; ++halving) {
      trial = x - step;
      trial_f = distort(trial, &trial_J) - xy_d;
      trial_residual = trial_f.norm();
      if (trial_residual < residual || trial_residual <= tolerance) break;
      step *= 0.5;
    }
    if (!(trial_residual < residual)) break;  // rounding floor reached
    x = trial;
    f = trial_f;
    J = trial_J;
    residual = trial_residual;
  }
  // Accept only a root inside the monotonic domain: det J > 0 (the lens does not fold back).
  if (!(residual < 1e-11 * (1 + xy_d.norm())) || !(J.determinant() > 0)) return std::nullopt;
  return x;
}

Eigen::Vector2d BrownCamera::project(const Eigen::Vector3d& p_cam, Eigen::Matrix<double, 2, 3>* d_q_d_p,
                                     Eigen::MatrixXd* d_q_d_params) const {
  SG_EXPECTS(p_cam.z() > 0);
  const double inv_z = 1 / p_cam.z();
  const Eigen::Vector2d xy_u(p_cam.x() * inv_z, p_cam.y() * inv_z);
  Eigen::Matrix2d d_xd_d_xu;
  Eigen::Matrix<double, 2, 8> d_xd_d_dist;
  const Eigen::Vector2d xy_d =
      distort(xy_u, d_q_d_p ? &d_xd_d_xu : nullptr, d_q_d_params ? &d_xd_d_dist : nullptr);
  if (d_q_d_p) {
    Eigen::Matrix<double, 2, 3> d_xu_d_p;
    d_xu_d_p << inv_z, 0, -xy_u.x() * inv_z, 0, inv_z, -xy_u.y() * inv_z;
    *d_q_d_p = Eigen::DiagonalMatrix<double, 2>(fx, fy) * d_xd_d_xu * d_xu_d_p;
  }
  if (d_q_d_params) {
    const int n = static_cast<int>(model);
    d_q_d_params->setZero(2, 4 + n);
    (*d_q_d_params)(0, 0) = xy_d.x();
    (*d_q_d_params)(1, 1) = xy_d.y();
    (*d_q_d_params)(0, 2) = 1;
    (*d_q_d_params)(1, 3) = 1;
    d_q_d_params->block(0, 4, 1, n) = fx * d_xd_d_dist.row(0).head(n);
    d_q_d_params->block(1, 4, 1, n) = fy * d_xd_d_dist.row(1).head(n);
  }
  return normalized_to_pixel(xy_d);
}

std::optional<Eigen::Vector2d> BrownCamera::project_if_in_front(const Eigen::Vector3d& p_cam) const {
  if (!(p_cam.z() > 0) || !p_cam.allFinite()) return std::nullopt;
  return project(p_cam);
}

std::optional<Eigen::Vector3d> BrownCamera::unproject(const Eigen::Vector2d& q_px) const {
  const auto xy_u = undistort(pixel_to_normalized(q_px));
  if (!xy_u) return std::nullopt;
  return Eigen::Vector3d(xy_u->x(), xy_u->y(), 1.0);
}

bool BrownCamera::has_distortion() const {
  for (double c : dist)
    if (c != 0) return true;
  return false;
}

BrownCamera BrownCamera::without_distortion() const {
  BrownCamera ideal = *this;
  ideal.dist.fill(0);
  return ideal;
}

BrownCamera BrownCamera::zoomed(double zoom) const {
  SG_EXPECTS(zoom > 0);
  BrownCamera z = *this;
  z.fx *= zoom;
  z.fy *= zoom;
  return z;
}

cv::Mat BrownCamera::camera_matrix() const {
  return (cv::Mat_<double>(3, 3) << fx, 0, cx, 0, fy, cy, 0, 0, 1);
}

cv::Mat BrownCamera::dist_coeffs() const {
  const int n = static_cast<int>(model);
  cv::Mat D(1, n, CV_64F);
  for (int i = 0; i < n; ++i) D.at<double>(0, i) = dist[static_cast<size_t>(i)];
  return D;
}

BrownCamera BrownCamera::from_opencv(const cv::Mat& K, const cv::Mat& D, cv::Size image_size,
                                     const std::string& where) {
  if (K.rows != 3 || K.cols != 3 || K.channels() != 1) {
    throw Error("camera matrix must be 3x3, got " + std::to_string(K.rows) + "x" + std::to_string(K.cols),
                where);
  }
  cv::Mat K64, D64;
  K.convertTo(K64, CV_64F);
  if (!cv::checkRange(K64)) throw Error("camera matrix has a non-finite value", where);
  const int n = static_cast<int>(D.total());
  if (!D.empty() && (D.rows != 1 && D.cols != 1)) throw Error("distortion must be a 1xN vector", where);
  if (n != 4 && n != 5 && n != 8 && n != 0) {
    throw Error("distortion must have 4, 5 or 8 coefficients (OpenCV order), got " + std::to_string(n),
                where);
  }
  BrownCamera cam;
  cam.fx = K64.at<double>(0, 0);
  cam.fy = K64.at<double>(1, 1);
  cam.cx = K64.at<double>(0, 2);
  cam.cy = K64.at<double>(1, 2);
  if (!(cam.fx > 0) || !(cam.fy > 0)) throw Error("focal length must be positive", where);
  if (K64.at<double>(0, 1) != 0 || K64.at<double>(1, 0) != 0 || K64.at<double>(2, 0) != 0 ||
      K64.at<double>(2, 1) != 0 || K64.at<double>(2, 2) != 1) {
    throw Error("camera matrix must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew)", where);
  }
  if (n > 0) {
    D.reshape(1, 1).convertTo(D64, CV_64F);
    if (!cv::checkRange(D64)) throw Error("distortion has a non-finite value", where);
    for (int i = 0; i < n; ++i) cam.dist[static_cast<size_t>(i)] = D64.at<double>(0, i);
  }
  cam.model = n == 4 ? DistortionModel::k4 : n == 8 ? DistortionModel::k8 : DistortionModel::k5;
  cam.width = image_size.width;
  cam.height = image_size.height;
  return cam;
}

}  // namespace stereoguide
