#pragma once
// Geometry shared by the stair stages (stairs/stair_detector.hpp): ideal (undistorted) ↔ distorted
// left pixels, floor points of image points (the ground-plane constraint, METHODS A3), heights on
// the vertical riser plane through a baseline, and the distance and yaw of a floor line
// (DESIGN.md `stairs`). Lines are in ideal left-image pixels unless a name says otherwise.
// Frames and pixels: docs/conventions.md.
#include <Eigen/Core>
#include <optional>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/features/line_fit.hpp"

namespace stereoguide::stairs {

struct LineSegmentPx {  // distorted left-image pixels, for drawing
  Eigen::Vector2d a, b;
};

// Ideal (undistorted) pixel ↔ distorted pixel of a camera; nullopt where undistortion fails.
std::optional<Eigen::Vector2d> to_ideal_px(const BrownCamera& cam, const Eigen::Vector2d& q_px);
Eigen::Vector2d to_distorted_px(const BrownCamera& cam, const Eigen::Vector2d& q_ideal);

// The floor point (left frame) seen at an ideal left pixel; nullopt when its ray misses the floor
// in front of the camera. Precondition: rig.ground.
std::optional<Eigen::Vector3d> floor_point_of_ideal_px(const StereoRig& rig,
                                                       const Eigen::Vector2d& q_ideal);

// Mean height above the floor of 9 points of an image line where their rays meet the vertical
// riser plane through floor points a, b (left frame). nullopt if a and b coincide or no ray meets
// the plane.
std::optional<double> height_on_riser(const StereoRig& rig, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const features::RefinedLine& line);

// The fraction of a baseline's extent that a line above it covers, both measured along the
// stair's width: the line's ends cut the vertical riser plane through the baseline's floor points
// and are projected on the baseline. nullopt if a ray misses the floor or the plane.
std::optional<double> riser_top_coverage(const StereoRig& rig, const features::RefinedLine& base,
                                         const features::RefinedLine& top);

// The same line with its normal, direction and extent turned around.
features::RefinedLine reversed(features::RefinedLine line);

// A refined line's segment in distorted pixels.
LineSegmentPx segment_px(const BrownCamera& cam, const features::RefinedLine& line);

// From two floor points (left frame) and the ground plane: distance along the floor from the point
// under the camera to the line through them (perpendicular), and the yaw of the line's normal
// pointing away from the camera, counter-clockwise seen from above, from the camera's forward
// direction projected on the floor (DESIGN.md `stairs`).
struct FloorLineMeasure {
  double distance_m = 0;
  double yaw_deg = 0;
  Eigen::Vector3d normal_away_left;  // unit, in the floor plane
};
FloorLineMeasure measure_floor_line(const GroundPlane& ground, const Eigen::Vector3d& a_left,
                                    const Eigen::Vector3d& b_left);

}  // namespace stereoguide::stairs
