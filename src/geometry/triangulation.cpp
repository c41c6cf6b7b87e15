#include "stereoguide/geometry/triangulation.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide {

double StereoPoint::reprojection_rms_px() const {
  return std::sqrt((residual_left_px.squaredNorm() + residual_right_px.squaredNorm()) / 4.0);
}

std::optional<StereoPoint> reproject(const StereoRig& rig, const Eigen::Vector3d& p_left,
                                     const Eigen::Vector2d& q_left_px,
                                     const Eigen::Vector2d& q_right_px) {
  const Eigen::Vector3d p_right = rig.T_right_left * p_left;
  const auto ql = rig.left.project_if_in_front(p_left);
  const auto qr = rig.right.project_if_in_front(p_right);
  if (!ql || !qr) return std::nullopt;
  return StereoPoint{p_left, *ql - q_left_px, *qr - q_right_px};
}

namespace {
struct Rays {
  Eigen::Vector3d left;   // (x, y, 1) in the left frame
  Eigen::Vector3d right;  // (x, y, 1) in the right frame
};
std::optional<Rays> undistorted_rays(const StereoRig& rig, const Eigen::Vector2d& ql,
                                     const Eigen::Vector2d& qr) {
  const auto rl = rig.left.unproject(ql);
  const auto rr = rig.right.unproject(qr);
  if (!rl || !rr) return std::nullopt;
  return Rays{*rl, *rr};
}
}  // namespace

std::optional<StereoPoint> triangulate_linear(const StereoRig& rig,
                                              const Eigen::Vector2d& q_left_px,
                                              const Eigen::Vector2d& q_right_px) {
  const auto rays = undistorted_rays(rig, q_left_px, q_right_px);
  if (!rays) return std::nullopt;
  // Rows x·P3 − P1 and y·P3 − P2 for P_left = [I | 0], P_right = [R | T] (normalised cameras).
  Eigen::Matrix<double, 3, 4> P_left = Eigen::Matrix<double, 3, 4>::Zero();
  P_left.leftCols<3>().setIdentity();
  Eigen::Matrix<double, 3, 4> P_right;
  P_right.leftCols<3>() = rig.T_right_left.linear();
  P_right.col(3) = rig.T_right_left.translation();
  Eigen::Matrix4d A;
  A.row(0) = rays->left.x() * P_left.row(2) - P_left.row(0);
  A.row(1) = rays->left.y() * P_left.row(2) - P_left.row(1);
  A.row(2) = rays->right.x() * P_right.row(2) - P_right.row(0);
  A.row(3) = rays->right.y() * P_right.row(2) - P_right.row(1);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (!(std::abs(X.w()) > 1e-15)) return std::nullopt;
  return reproject(rig, X.hnormalized(), q_left_px, q_right_px);
}

std::optional<StereoPoint> triangulate_midpoint(const StereoRig& rig,
                                                const Eigen::Vector2d& q_left_px,
                                                const Eigen::Vector2d& q_right_px) {
  const auto rays = undistorted_rays(rig, q_left_px, q_right_px);
  if (!rays) return std::nullopt;
  // Both rays in the left frame: c_l = 0, d_l; c_r = −Rᵀ T, d_r = Rᵀ ray_r.
  const Eigen::Isometry3d T_left_right = rig.T_left_right();
  const Eigen::Vector3d c_l = Eigen::Vector3d::Zero(), d_l = rays->left.normalized();
  const Eigen::Vector3d c_r = T_left_right.translation(),
                        d_r = (T_left_right.linear() * rays->right).normalized();
  // Minimise |c_l + s d_l − (c_r + t d_r)|²: 2×2 normal equations.
  const Eigen::Vector3d w = c_l - c_r;
  const double b = d_l.dot(d_r), d = d_l.dot(w), e = d_r.dot(w);
  const double denom = 1 - b * b;
  if (!(denom > 1e-14)) return std::nullopt;
  const double s = (b * e - d) / denom, t = (e - b * d) / denom;
  if (!(s > 0) || !(t > 0)) return std::nullopt;
  const Eigen::Vector3d p = 0.5 * ((c_l + s * d_l) + (c_r + t * d_r));
  return reproject(rig, p, q_left_px, q_right_px);
}

Eigen::Matrix3d triangulation_covariance(const StereoRig& rig, const Eigen::Vector3d& p_left,
                                         double sigma_px) {
  const Eigen::Vector3d p_right = rig.T_right_left * p_left;
  SG_EXPECTS(p_left.z() > 0 && p_right.z() > 0);
  Eigen::Matrix<double, 2, 3> J_l, J_r;
  rig.left.project(p_left, &J_l);
  rig.right.project(p_right, &J_r);
  Eigen::Matrix<double, 4, 3> J;
  J.topRows<2>() = J_l;
  J.bottomRows<2>() = J_r * rig.T_right_left.linear();
  return sigma_px * sigma_px * (J.transpose() * J).inverse();
}

}  // namespace stereoguide
