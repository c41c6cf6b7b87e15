#pragma once
// Two-view triangulation for a calibrated rig (left camera frame; docs/conventions.md).
// Pixels are the cameras' real (distorted) pixels; they are undistorted here.
#include <Eigen/Core>
#include <optional>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide {

struct StereoPoint {
  Eigen::Vector3d p_left;            // metres, left camera frame
  Eigen::Vector2d residual_left_px;  // reprojected − measured
  Eigen::Vector2d residual_right_px;
  // RMS of the four residual components (px).
  double reprojection_rms_px() const;
};

// Linear (DLT) triangulation on undistorted normalised coordinates, minimising the algebraic error
// of the two rays' projection equations (Hartley–Zisserman §12.2). nullopt when a pixel cannot be
// undistorted or the point lies behind either camera.
std::optional<StereoPoint> triangulate_linear(const StereoRig& rig,
                                              const Eigen::Vector2d& q_left_px,
                                              const Eigen::Vector2d& q_right_px);

// Midpoint of the common perpendicular of the two back-projected rays. nullopt as above, and when
// the rays are parallel (zero or near-zero disparity).
std::optional<StereoPoint> triangulate_midpoint(const StereoRig& rig,
                                                const Eigen::Vector2d& q_left_px,
                                                const Eigen::Vector2d& q_right_px);

// Reprojection of a left-frame point into both cameras; nullopt if behind either camera.
std::optional<StereoPoint> reproject(const StereoRig& rig, const Eigen::Vector3d& p_left,
                                     const Eigen::Vector2d& q_left_px,
                                     const Eigen::Vector2d& q_right_px);

// First-order covariance (m²) of a triangulated point given isotropic pixel noise sigma_px in both
// images: σ² (Jᵀ J)⁻¹ with J the 4×3 Jacobian of the two projections at p_left.
Eigen::Matrix3d triangulation_covariance(const StereoRig& rig, const Eigen::Vector3d& p_left,
                                         double sigma_px);

}  // namespace stereoguide
