#pragma once
// The ground-plane constraint (METHODS A3, paper A §III.C). Conventions: docs/conventions.md.
//
// A point (X, Y) of a plane whose frame is T_camera_plane (the plane is its z = 0) projects to the
// ideal (undistorted) pixel q with  k (u, v, 1)ᵀ = H (X, Y, 1)ᵀ,  H = K [r1 r2 t]  (h33 = 1).
// With H_l and H_r for the two cameras, right → left pixels of plane points are H_rl = H_l H_r⁻¹.
// Equivalently, for a plane n·X + d = 0 in the left frame, the left → right map is
// K_r (R − T nᵀ / d) K_l⁻¹ (the classic plane-induced homography); tests check both agree.
// All homographies here act on *undistorted* pixels: undistort points first.
#include <Eigen/Geometry>
#include <optional>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide {

Eigen::Matrix3d camera_matrix(const BrownCamera& camera);

// H = K [r1 r2 t], normalised so h33 = 1. Precondition: the plane's origin is not on the camera's
// principal plane (t_z ≠ 0 after normalisation would be undefined).
Eigen::Matrix3d plane_to_image_homography(const Eigen::Matrix3d& K,
                                          const Eigen::Isometry3d& T_camera_plane);

// A floor frame for a ground plane given in the left camera frame: origin at the foot of the
// camera (the plane point nearest the camera centre), z along the plane normal (up, toward the
// camera), x along the camera's optical axis projected on the floor (forward), y = z × x (left).
// Returns T_left_floor (floor → left camera). Precondition: optical axis not perpendicular to
// the floor.
Eigen::Isometry3d T_left_floor(const GroundPlane& ground);

// Floor homographies of the two cameras of a rig (ideal pinhole K of each camera), and the
// plane-induced map right → left, H_rl = H_l H_r⁻¹. Precondition: rig.ground has a value.
struct FloorHomographies {
  Eigen::Matrix3d H_left;   // floor (X, Y) → left ideal pixel
  Eigen::Matrix3d H_right;  // floor (X, Y) → right ideal pixel
  Eigen::Matrix3d H_right_to_left;
  Eigen::Isometry3d T_left_floor;
};
FloorHomographies floor_homographies(const StereoRig& rig);

// Plane n·X + d = 0 in the left frame → homography left ideal pixels → right ideal pixels.
Eigen::Matrix3d plane_induced_homography_left_to_right(const StereoRig& rig,
                                                       const Eigen::Vector3d& n_left, double d_m);

// Applies a homography to a pixel; nullopt when the point maps to infinity.
std::optional<Eigen::Vector2d> apply_homography(const Eigen::Matrix3d& H, const Eigen::Vector2d& q);

// Intersection of the ray origin + t·direction (t > 0) with the plane n·X + d = 0; nullopt if the
// ray is parallel to the plane or the intersection is behind the origin.
std::optional<Eigen::Vector3d> intersect_ray_plane(const Eigen::Vector3d& origin,
                                                   const Eigen::Vector3d& direction,
                                                   const Eigen::Vector3d& n, double d);

// The "floor constraint" measurement from ONE image: the (distorted) left pixel of a point known to
// lie on the ground plane → its 3-D position in the left camera frame.
std::optional<Eigen::Vector3d> floor_point_from_left_pixel(const StereoRig& rig,
                                                           const Eigen::Vector2d& q_left_px);

}  // namespace stereoguide
