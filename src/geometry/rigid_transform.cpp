#include "stereoguide/geometry/rigid_transform.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace stereoguide {

std::optional<RigidFit> fit_rigid_transform(const std::vector<Eigen::Vector3d>& p_src,
                                            const std::vector<Eigen::Vector3d>& p_dst) {
  const size_t n = p_src.size();
  if (n < 3 || p_dst.size() != n) return std::nullopt;
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (size_t i = 0; i < n; ++i) {
    if (!p_src[i].allFinite() || !p_dst[i].allFinite()) return std::nullopt;
    src.col(static_cast<Eigen::Index>(i)) = p_src[i];
    dst.col(static_cast<Eigen::Index>(i)) = p_dst[i];
  }
  // The rotation is determined only if the centred source points span at least a plane.
  const Eigen::Matrix3Xd centred = src.colwise() - src.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred);
  const auto sv = svd.singularValues();
  if (!(sv(1) > 1e-9 * std::max(1.0, sv(0)))) return std::nullopt;
  Eigen::Isometry3d T(Eigen::umeyama(src, dst, false));
  double sum_sq = 0;
  for (Eigen::Index i = 0; i < src.cols(); ++i)
    sum_sq += (T * src.col(i) - dst.col(i)).squaredNorm();
  return RigidFit{T, std::sqrt(sum_sq / static_cast<double>(n))};
}

Eigen::Matrix3d rotation_from_quaternion(double q0, double q1, double q2, double q3) {
  Eigen::Matrix3d R;
  R << q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2),
      2 * (q1 * q2 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1),
      2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
  return R;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

namespace {
// V(ω) = I + (1 − cos θ)/θ² [ω]× + (θ − sin θ)/θ³ [ω]×², with series near θ = 0.
Eigen::Matrix3d left_jacobian_so3(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  const Eigen::Matrix3d W = skew(omega);
  double a, b;
  if (theta < 1e-5) {
    a = 0.5 - theta * theta / 24;
    b = 1.0 / 6 - theta * theta / 120;
  } else {
    a = (1 - std::cos(theta)) / (theta * theta);
    b = (theta - std::sin(theta)) / (theta * theta * theta);
  }
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}
}  // namespace

Eigen::Isometry3d se3_exp(const Eigen::Matrix<double, 6, 1>& xi) {
  const Eigen::Vector3d rho = xi.head<3>(), omega = xi.tail<3>();
  const double theta = omega.norm();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = theta > 0 ? Eigen::AngleAxisd(theta, omega / theta).toRotationMatrix()
                         : Eigen::Matrix3d::Identity();
  T.translation() = left_jacobian_so3(omega) * rho;
  return T;
}

Eigen::Matrix<double, 6, 1> se3_log(const Eigen::Isometry3d& T) {
  const Eigen::AngleAxisd aa(T.linear());
  const Eigen::Vector3d omega = aa.angle() * aa.axis();
  Eigen::Matrix<double, 6, 1> xi;
  xi.head<3>() = left_jacobian_so3(omega).inverse() * T.translation();
  xi.tail<3>() = omega;
  return xi;
}

double rotation_angle_between(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const double c = std::clamp(((R_a.transpose() * R_b).trace() - 1) / 2, -1.0, 1.0);
  // acos loses precision near 0 and π; atan2 of the sine/cosine parts does not.
  const Eigen::Matrix3d D = R_a.transpose() * R_b;
  const Eigen::Vector3d s(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1));
  return std::atan2(0.5 * s.norm(), c);
}

bool is_rotation(const Eigen::Matrix3d& R, double tol) {
  if (!R.allFinite()) return false;
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= tol &&
         std::abs(R.determinant() - 1) <= tol;
}

}  // namespace stereoguide
