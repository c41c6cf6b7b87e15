#pragma once
// Building camera poses in the world frame (x forward, y left, z up; floor z = 0; REP-103) for an
// OpenCV camera frame (x right, y down, z forward). See docs/conventions.md.
#include <Eigen/Geometry>

namespace stereoguide {

// Rotation that takes camera-frame vectors to the world for a camera looking along world +x with
// its image x to world −y and image y to world −z (zero yaw, pitch, roll).
Eigen::Matrix3d R_world_camera_forward();

// Pose of a camera at `position_world`, heading `yaw_rad` (counter-clockwise about z, from +x),
// pitched down by `pitch_down_rad`, rolled by `roll_rad` about its optical axis (clockwise in the
// image positive). Maps camera-frame points to the world: p_world = T * p_camera.
Eigen::Isometry3d T_world_camera_from_angles(const Eigen::Vector3d& position_world, double yaw_rad,
                                             double pitch_down_rad, double roll_rad = 0);

// Camera at `eye_world` whose optical axis passes through `target_world`; `up_world` fixes roll
// (image y points away from it). Precondition: target != eye and not parallel to up.
Eigen::Isometry3d T_world_camera_look_at(
    const Eigen::Vector3d& eye_world, const Eigen::Vector3d& target_world,
    const Eigen::Vector3d& up_world = Eigen::Vector3d::UnitZ());

}  // namespace stereoguide
