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

// Rectification of a rig (OpenCV stereoRectify's outputs and names): R1 rotates left-camera
// coordinates into the common rectified frame, R2 rotates right-camera coordinates into a frame
// parallel to it; P1 = K'[I | 0] and P2 = K'[I | t] project points of the common frame into the
// rectified left and right images (t = R2·T, so P2(0,3) = f'·t_x for a horizontal rig); Q maps
// (u, v, disparity, 1) of the rectified left image to homogeneous 3-D points of that frame.
struct StereoRectification {
  Eigen::Matrix3d R1 = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R2 = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 4> P1 = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Matrix<double, 3, 4> P2 = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
};

struct StereoRig {
  BrownCamera left;
  BrownCamera right;
  Eigen::Isometry3d T_right_left = Eigen::Isometry3d::Identity();
  std::optional<GroundPlane> ground;
  // Present when the rig was rectified (`stereoguide rectify`) or read from a file that carries
  // one (R1 R2 P1 P2 Q keys, a ROS camera_info pair).
  std::optional<StereoRectification> rectification;

  double baseline_m() const { return T_right_left.translation().norm(); }
  // Angle between the two optical axes (0 for a parallel rig; vergence adds to it).
  double optical_axes_angle_rad() const;
  Eigen::Isometry3d T_left_right() const { return T_right_left.inverse(); }
  cv::Size image_size() const { return {left.width, left.height}; }
};

}  // namespace stereoguide
