#pragma once
// The ball's centre and radius from its silhouettes (METHODS A7; the sphere-projection correction
// asked for in issue 5). Frames: docs/conventions.md; results in the left camera frame.
//
// Why not triangulate the blob centres: a sphere seen off-axis projects to an ellipse whose centre
// is displaced outward from the projection of the sphere's centre (by ≈ r_px² · tan θ / f for a
// ball θ off the axis), and lens distortion bends the silhouette further. The silhouette is exact
// in ray space instead: the rays from a camera centre o that graze a sphere (X, R) form a circular
// cone about the direction X − o, i.e. every edge ray u_i (unit, undistorted) satisfies
//
//     ‖(X − o) × u_i‖ = R                                       (tangency)
//
// Single view (fit_silhouette_cone): u_i · a = cos α for the cone axis a and half-angle α; with
// w = a / cos α this is linear, u_i · w = 1, solved in least squares; a = w/‖w‖, cos α = 1/‖w‖,
// and sin α = R / ‖X − o‖ (one view gives the direction exactly, the distance only up to R).
// Two views (fit_sphere_stereo): Gauss–Newton on (X, R) over the tangency residuals of both
// cameras' edge rays, r_i = (‖(X − o) × u_i‖ − R) / ‖X − o‖ (radians), Huber-weighted; started from
// the midpoint triangulation of the two cone axes. This is the maximum-likelihood sphere for
// isotropic angular edge noise, and it removes the off-axis bias exactly.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "stereoguide/camera/brown_camera.hpp"
#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::ball {

struct SilhouetteCone {
  Eigen::Vector3d axis_camera;  // unit direction to the sphere centre, camera frame
  double half_angle_rad = 0;
  double rms_rad = 0;  // RMS of (angle(u_i, axis) − α)
  // Pixel where the sphere centre projects (≠ the silhouette's centre off-axis).
  Eigen::Vector2d center_projection_px;
};

// nullopt with fewer than 5 edge points, an edge pixel that cannot be undistorted, or a
// degenerate fit.
std::optional<SilhouetteCone> fit_silhouette_cone(const BrownCamera& camera,
                                                  const std::vector<Eigen::Vector2d>& edge_px);

struct SphereEstimate {
  Eigen::Vector3d center_left;  // metres, left camera frame
  double radius_m = 0;
  double rms_rad = 0;               // RMS tangency residual (radians); × f ≈ pixels
  double rms_px = 0;                // rms_rad × mean focal length
  Eigen::Matrix3d covariance_left;  // first-order covariance of center_left (m²)
  int edges_used = 0;
  int iterations = 0;
};

struct SphereFitOptions {
  int max_iterations = 15;
  double huber_px = 0.5;  // Huber threshold of the tangency residual, pixels
};

std::optional<SphereEstimate> fit_sphere_stereo(const StereoRig& rig,
                                                const std::vector<Eigen::Vector2d>& edge_left_px,
                                                const std::vector<Eigen::Vector2d>& edge_right_px,
                                                const SphereFitOptions& options = {});

}  // namespace stereoguide::ball
