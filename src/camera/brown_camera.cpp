#include "stereoguide/camera/brown_camera.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "stereoguide/core/error.hpp"

namespace stereoguide {

namespace {

// The coefficients the model actually uses: with 4 coefficients k3..k6 are 0, with 5 k4..k6 are 0,
// whatever the unused trailing entries of `dist` hold (dist_coeffs() and num_params() agree).
struct Coefficients {
  double k1, k2, p1, p2, k3, k4, k5, k6;
};

Coefficients used_coefficients(const BrownCamera& camera) {
  const int n = static_cast<int>(camera.model);
  const auto& c = camera.dist;
  return {c[0],
          c[1],
          c[2],
          c[3],
          n >= 5 ? c[4] : 0.0,
          n == 8 ? c[5] : 0.0,
          n == 8 ? c[6] : 0.0,
          n == 8 ? c[7] : 0.0};
}

// Radial part only: g(r) = r · a(s)/b(s), s = r², a = 1 + k1 s + k2 s² + k3 s³,
// b = 1 + k4 s + k5 s² + k6 s³, must increase on [0, r] for the distortion to be invertible there
// (the lens does not fold back). dg/dr = P(s) / b(s)² with
//   P(s) = a b + 2 s (a' b − a b') = Σ_ij a_i b_j (1 + 2i − 2j) s^(i+j)   (degree ≤ 6),
// so the condition is P > 0 and b > 0 on [0, s_max]. Cheap sufficient test first: the constant
// term plus every negative coefficient at s_max; if that is inconclusive (strong distortion near
// the image corners), P and b are checked at 16 values of r evenly spaced in (0, r_max] — a fold
// narrower than r_max/16 would be missed, which no physical lens has.
bool radially_monotonic_up_to(const Coefficients& c, double s_max) {
  const double a[4] = {1, c.k1, c.k2, c.k3}, b[4] = {1, c.k4, c.k5, c.k6};
  double P[7] = {0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) P[i + j] += a[i] * b[j] * (1 + 2 * (i - j));
  double lower_P = P[0], lower_b = 1, s_pow = 1;
  for (int k = 1; k < 7; ++k) {
    s_pow *= s_max;
    lower_P += std::min(0.0, P[k]) * s_pow;
    if (k < 4) lower_b += std::min(0.0, b[k]) * s_pow;
  }
  if (lower_P > 0 && lower_b > 0) return true;
  const double r_max = std::sqrt(s_max);
  constexpr int kSamples = 16;
  for (int n = 1; n <= kSamples; ++n) {
    const double r = r_max * n / kSamples, s = r * r;
    double p = P[6];
    for (int k = 5; k >= 0; --k) p = p * s + P[k];
    const double den = 1 + s * (b[1] + s * (b[2] + s * b[3]));
    if (!(p > 0) || !(den > 0)) return false;
  }
  return true;
}

}  // namespace

Eigen::Vector2d BrownCamera::distort(const Eigen::Vector2d& xy_u, Eigen::Matrix2d* d_xd_d_xu,
                                     Eigen::Matrix<double, 2, 8>* d_xd_d_dist) const {
  const double x = xy_u.x(), y = xy_u.y();
  const auto [k1, k2, p1, p2, k3, k4, k5, k6] = used_coefficients(*this);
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
    J.col(0) << x * r2 * inv_den, y * r2 * inv_den;      // k1
    J.col(1) << x * r4 * inv_den, y * r4 * inv_den;      // k2
    J.col(2) << 2 * x * y, r2 + 2 * y * y;               // p1
    J.col(3) << r2 + 2 * x * x, 2 * x * y;               // p2
    J.col(4) << x * r6 * inv_den, y * r6 * inv_den;      // k3
    J.col(5) << -x * r2 * num_den2, -y * r2 * num_den2;  // k4
    J.col(6) << -x * r4 * num_den2, -y * r4 * num_den2;  // k5
    J.col(7) << -x * r6 * num_den2, -y * r6 * num_den2;  // k6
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
  const double tolerance = 4e-16 * (1 + xy_d.norm());  // rounding floor: stop here
  const double accept = 1e-13 * (1 + xy_d.norm());     // converged enough to return
  bool polishing = false;
  for (int iteration = 0; iteration < 60 && residual > tolerance; ++iteration) {
    // Newton converges quadratically: once below `accept`, one more step reaches the rounding
    // floor; further steps only shuffle rounding noise.
    if (residual < accept) {
      if (polishing) break;
      polishing = true;
    }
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
      if (residual < accept) break;  // at the rounding floor no step improves: do not search
      step *= 0.5;
    }
    if (!(trial_residual < residual)) break;  // rounding floor reached
    x = trial;
    f = trial_f;
    J = trial_J;
    residual = trial_residual;
  }
  // Accept only a converged root (1e-13 normalised ≈ 1e-10 px for f ≤ 1000 px) inside the
  // model's valid domain: det J > 0 there and the radial map increasing from the centre out to it,
  // so this is the root a real lens images, not one beyond a fold.
  if (!(residual < accept) || !(J.determinant() > 0)) return std::nullopt;
  if (!radially_monotonic_up_to(used_coefficients(*this), x.squaredNorm())) return std::nullopt;
  return x;
}

Eigen::Vector2d BrownCamera::project(const Eigen::Vector3d& p_cam,
                                     Eigen::Matrix<double, 2, 3>* d_q_d_p,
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

std::optional<Eigen::Vector2d> BrownCamera::project_if_in_front(
    const Eigen::Vector3d& p_cam) const {
  if (!(p_cam.z() > 0) || !p_cam.allFinite()) return std::nullopt;
  return project(p_cam);
}

std::optional<Eigen::Vector3d> BrownCamera::unproject(const Eigen::Vector2d& q_px) const {
  const auto xy_u = undistort(pixel_to_normalized(q_px));
  if (!xy_u) return std::nullopt;
  return Eigen::Vector3d(xy_u->x(), xy_u->y(), 1.0);
}

bool BrownCamera::has_distortion() const {
  const int n = static_cast<int>(model);
  for (int i = 0; i < n; ++i)
    if (dist[static_cast<size_t>(i)] != 0) return true;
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
    throw Error(
        "camera matrix must be 3x3, got " + std::to_string(K.rows) + "x" + std::to_string(K.cols),
        where);
  }
  cv::Mat K64, D64;
  K.convertTo(K64, CV_64F);
  if (!cv::checkRange(K64)) throw Error("camera matrix has a non-finite value", where);
  const int n = static_cast<int>(D.total());
  if (!D.empty() && (D.rows != 1 && D.cols != 1))
    throw Error("distortion must be a 1xN vector", where);
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14 && n != 0) {
    throw Error(
        "distortion must have 4, 5 or 8 coefficients (OpenCV order), got " + std::to_string(n),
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
    // OpenCV's calibrateCamera/stereoCalibrate with CALIB_RATIONAL_MODEL return 14 coefficients
    // (k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4 τx τy); the thin-prism and tilt terms are zero unless
    // their flags were set. Accept them when zero, refuse them otherwise (not in this model).
    for (int i = 8; i < n; ++i) {
      if (D64.at<double>(0, i) != 0) {
        throw Error(
            "thin-prism/tilted distortion terms (coefficients 9-14) are not supported; got " +
                std::to_string(D64.at<double>(0, i)) + " at index " + std::to_string(i),
            where);
      }
    }
    for (int i = 0; i < std::min(n, 8); ++i)
      cam.dist[static_cast<size_t>(i)] = D64.at<double>(0, i);
  }
  cam.model = n == 4 ? DistortionModel::k4 : n >= 8 ? DistortionModel::k8 : DistortionModel::k5;
  cam.width = image_size.width;
  cam.height = image_size.height;
  return cam;
}

}  // namespace stereoguide
