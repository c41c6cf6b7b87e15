#include "stereoguide/geometry/poses.hpp"

#include "stereoguide/core/error.hpp"

namespace stereoguide {

Eigen::Matrix3d R_world_camera_forward() {
  Eigen::Matrix3d R;
  // columns: camera x, y, z axes expressed in the world
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  return R;
}

Eigen::Isometry3d T_world_camera_from_angles(const Eigen::Vector3d& position_world, double yaw_rad,
                                             double pitch_down_rad, double roll_rad) {
  // yaw about world z, then pitch about the camera's own x (down is positive: optical axis tilts
  // toward the floor), then roll about the optical axis.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      R_world_camera_forward() *
      Eigen::AngleAxisd(-pitch_down_rad, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = position_world;
  return T;
}

Eigen::Isometry3d T_world_camera_look_at(const Eigen::Vector3d& eye_world,
                                         const Eigen::Vector3d& target_world,
                                         const Eigen::Vector3d& up_world) {
  const Eigen::Vector3d z = (target_world - eye_world).normalized();
  SG_EXPECTS(z.allFinite());
  Eigen::Vector3d x = z.cross(up_world);
  SG_EXPECTS(x.norm() > 1e-9);
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye_world;
  return T;
}

}  // namespace stereoguide
