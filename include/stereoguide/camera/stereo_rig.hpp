#pragma once
// A calibrated stereo pair (DESIGN.md "Conventions"; docs/conventions.md).
// The left camera is the reference frame. X_right = R X_left + T is OpenCV's stereoCalibrate
// convention, i.e. (R, T) is T_right_left.
#include <Eigen/Geometry>
#include <optional>

#include "stereoguide/camera/brown_camera.hpp"

namespace stereoguide {

// Floor plane in the left camera frame: n · X + d = 0 with |n| = 1 and n pointing from the floor
// toward the camera, so d is the left camera's height above the floor (metres).
struct GroundPlane {
  Eigen::Vector3d normal_left = Eigen::Vector3d::UnitY() * -1.0;
  double d_m = 0;

  double signed_distance_m(const Eigen::Vector3d& p_left) const {
    return normal_left.dot(p_left) + d_m;
  }
  double camera_height_m() const { return d_m; }

  // Attitude of the left camera relative to the floor (docs/rig-file.md "Pitch and roll"); the
  // same angles as T_world_camera_from_angles (geometry/poses.hpp). With up = normal_left:
  //   up = (−sin(roll) cos(pitch), −cos(roll) cos(pitch), −sin(pitch))
  // pitch_down: optical axis below the horizontal, positive looking down;
  // roll: about the optical axis, positive when the camera's x axis turns toward its y axis
  //       (clockwise seen from behind the camera; the horizon then appears counter-clockwise).
  double pitch_down_rad() const;
  double roll_rad() const;
  // The plane of a left camera `height_m` above the floor with the attitude above.
  static GroundPlane from_height_pitch_roll(double height_m, double pitch_down_rad,
                                            double roll_rad = 0);
};

struct StereoRig {
  BrownCamera left;
  BrownCamera right;
  Eigen::Isometry3d T_right_left = Eigen::Isometry3d::Identity();
  std::optional<GroundPlane> ground;

  double baseline_m() const { return T_right_left.translation().norm(); }
  // Angle between the two optical axes (0 for a parallel rig; vergence adds to it).
  double optical_axes_angle_rad() const;
  Eigen::Isometry3d T_left_right() const { return T_right_left.inverse(); }
  cv::Size image_size() const { return {left.width, left.height}; }
};

}  // namespace stereoguide
