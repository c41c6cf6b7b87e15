#include "stereoguide/camera/stereo_rig.hpp"

#include <cmath>

namespace stereoguide {

// up = R_camera_world · e_z with R_world_camera = Rz(yaw) · F · Rx(−pitch) · Rz(roll) (poses.cpp),
// F^T e_z = (0, −1, 0): up = Rz(−roll) Rx(pitch) (0, −1, 0) = (−sr cp, −cr cp, −sp).
double GroundPlane::pitch_down_rad() const {
  const Eigen::Vector3d& n = normal_left;
  return std::atan2(-n.z(), std::hypot(n.x(), n.y()));
}

double GroundPlane::roll_rad() const { return std::atan2(-normal_left.x(), -normal_left.y()); }

GroundPlane GroundPlane::from_height_pitch_roll(double height_m, double pitch_down_rad,
                                                double roll_rad) {
  GroundPlane g;
  const double cp = std::cos(pitch_down_rad), sp = std::sin(pitch_down_rad);
  g.normal_left = Eigen::Vector3d(-std::sin(roll_rad) * cp, -std::cos(roll_rad) * cp, -sp);
  g.d_m = height_m;
  return g;
}

double StereoRig::optical_axes_angle_rad() const {
  // Right optical axis in the left frame: R_left_right e_z = Rᵀ e_z. atan2 keeps small angles
  // exact.
  const Eigen::Vector3d z_right_in_left =
      T_right_left.linear().transpose() * Eigen::Vector3d::UnitZ();
  return std::atan2(Eigen::Vector3d::UnitZ().cross(z_right_in_left).norm(), z_right_in_left.z());
}

}  // namespace stereoguide
