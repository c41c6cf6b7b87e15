#pragma once
// Rigid motions over Eigen (Sophus-style names: T_a_b maps b → a; docs/conventions.md).
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace stereoguide {

// Least-squares rigid fit p_dst ≈ T_dst_src · p_src (Kabsch / Umeyama without scale, via
// Eigen::umeyama). nullopt with fewer than 3 points, mismatched sizes, or a degenerate
// (collinear) configuration whose rotation is not determined.
struct RigidFit {
  Eigen::Isometry3d T_dst_src;
  double rms_m;  // RMS residual distance
};
std::optional<RigidFit> fit_rigid_transform(const std::vector<Eigen::Vector3d>& p_src,
                                            const std::vector<Eigen::Vector3d>& p_dst);

// Rotation from a unit quaternion (q0 scalar) as paper A writes it (METHODS A1).
Eigen::Matrix3d rotation_from_quaternion(double q0, double q1, double q2, double q3);

// Skew-symmetric matrix [v]× with [v]× w = v × w.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

// SE(3) exponential and logarithm, tangent ordered (translation, rotation vector).
Eigen::Isometry3d se3_exp(const Eigen::Matrix<double, 6, 1>& xi);
Eigen::Matrix<double, 6, 1> se3_log(const Eigen::Isometry3d& T);

// Angle (rad) of the relative rotation between two rotations, in [0, π].
double rotation_angle_between(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

// Orthonormal (within tol) with determinant +1.
bool is_rotation(const Eigen::Matrix3d& R, double tol = 1e-6);

}  // namespace stereoguide
