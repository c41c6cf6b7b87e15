#include "stereoguide/geometry/plane_homography.hpp"

#include <Eigen/LU>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide {

Eigen::Matrix3d camera_matrix(const BrownCamera& camera) {
  Eigen::Matrix3d K;
  K << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1;
  return K;
}

Eigen::Matrix3d plane_to_image_homography(const Eigen::Matrix3d& K,
                                          const Eigen::Isometry3d& T_camera_plane) {
  Eigen::Matrix3d Rt;
  Rt.col(0) = T_camera_plane.linear().col(0);
  Rt.col(1) = T_camera_plane.linear().col(1);
  Rt.col(2) = T_camera_plane.translation();
  Eigen::Matrix3d H = K * Rt;
  SG_EXPECTS(std::abs(H(2, 2)) > 1e-12);
  return H / H(2, 2);
}

Eigen::Isometry3d T_left_floor(const GroundPlane& ground) {
  const Eigen::Vector3d z = ground.normal_left.normalized();
  const Eigen::Vector3d origin = -ground.d_m * z;            // foot of the camera: n·p + d = 0
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - z * z.z();  // optical axis projected on the floor
  SG_EXPECTS(x.norm() > 1e-9);
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = origin;
  return T;
}

FloorHomographies floor_homographies(const StereoRig& rig) {
  SG_EXPECTS(rig.ground.has_value());
  FloorHomographies h;
  h.T_left_floor = T_left_floor(*rig.ground);
  h.H_left = plane_to_image_homography(camera_matrix(rig.left), h.T_left_floor);
  h.H_right =
      plane_to_image_homography(camera_matrix(rig.right), rig.T_right_left * h.T_left_floor);
  h.H_right_to_left = h.H_left * h.H_right.inverse();
  h.H_right_to_left /= h.H_right_to_left(2, 2);
  return h;
}

Eigen::Matrix3d plane_induced_homography_left_to_right(const StereoRig& rig,
                                                       const Eigen::Vector3d& n_left, double d_m) {
  SG_EXPECTS(std::abs(d_m) > 0);
  // X_r = R X_l + T and n·X_l = −d  ⇒  X_r = (R − T nᵀ/d) X_l.
  const Eigen::Matrix3d A =
      rig.T_right_left.linear() - rig.T_right_left.translation() * n_left.transpose() / d_m;
  Eigen::Matrix3d H = camera_matrix(rig.right) * A * camera_matrix(rig.left).inverse();
  return H / H(2, 2);
}

std::optional<Eigen::Vector2d> apply_homography(const Eigen::Matrix3d& H,
                                                const Eigen::Vector2d& q) {
  const Eigen::Vector3d x = H * q.homogeneous();
  if (!(std::abs(x.z()) > 1e-15)) return std::nullopt;
  return x.hnormalized();
}

std::optional<Eigen::Vector3d> intersect_ray_plane(const Eigen::Vector3d& origin,
                                                   const Eigen::Vector3d& direction,
                                                   const Eigen::Vector3d& n, double d) {
  const double denom = n.dot(direction);
  if (!(std::abs(denom) > 1e-15)) return std::nullopt;
  const double t = -(n.dot(origin) + d) / denom;
  if (!(t > 0) || !std::isfinite(t)) return std::nullopt;
  return origin + t * direction;
}

std::optional<Eigen::Vector3d> floor_point_from_left_pixel(const StereoRig& rig,
                                                           const Eigen::Vector2d& q_left_px) {
  SG_EXPECTS(rig.ground.has_value());
  const auto ray = rig.left.unproject(q_left_px);
  if (!ray) return std::nullopt;
  return intersect_ray_plane(Eigen::Vector3d::Zero(), *ray, rig.ground->normal_left,
                             rig.ground->d_m);
}

}  // namespace stereoguide
