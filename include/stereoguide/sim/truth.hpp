#pragma once
// Ground truth that comes with every rendered image: key points of the scene's primitives in the
// world and projected into a camera (with visibility), and a JSON writer (truth.json of
// `stereoguide sim render`). Frames and pixels: docs/conventions.md; JSON keys carry units.
#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "stereoguide/camera/brown_camera.hpp"
#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/sim/scene.hpp"

namespace stereoguide::sim {

// A world point seen by a camera.
struct ProjectedPoint {
  Eigen::Vector3d p_world;
  Eigen::Vector3d p_camera;
  std::optional<Eigen::Vector2d> q_px;  // nullopt behind the camera (or outside the lens model)
  bool in_image = false;                // q_px inside [−½, W − ½] × [−½, H − ½]
  bool occluded = false;                // another surface is hit first on the ray to the point
  bool visible() const { return q_px && in_image && !occluded; }
};

// Projects p_world into `camera` at T_world_camera. Occlusion: a ray from the camera centre
// toward the point hits something more than `occlusion_tolerance_m` before the point (so a point
// lying on a surface is not occluded by that surface).
ProjectedPoint project_point(const Scene& scene, const BrownCamera& camera,
                             const Eigen::Isometry3d& T_world_camera,
                             const Eigen::Vector3d& p_world, double occlusion_tolerance_m = 1e-6);
std::vector<ProjectedPoint> project_points(const Scene& scene, const BrownCamera& camera,
                                           const Eigen::Isometry3d& T_world_camera,
                                           const std::vector<Eigen::Vector3d>& p_world);

// Inner corners in OpenCV's object-point order: row r (along the board's y), column c (along x),
// index r·cols + c, at (c·square, r·square, 0) in the board frame. Returned in the world frame.
std::vector<Eigen::Vector3d> chessboard_corners_world(const Chessboard& board);
// The same in the board frame (cv::calibrateCamera's object points).
std::vector<Eigen::Vector3d> chessboard_corners_board(const Chessboard& board);

// Stair key points in the world (stair frame of scene.hpp; y_s = ±width/2, "left" = +y_s):
//   baseline: the bottom edge of the first riser, where it meets the floor (x_s = 0, z_s = 0);
//   riser_top_edges[i]: the top edge of riser i (x_s = i·tread, z_s = (i+1)·rise).
struct StairKeyPoints {
  Eigen::Vector3d baseline_left_world, baseline_right_world;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> riser_top_edges_world;  // (left, right)
};
StairKeyPoints stair_key_points(const Staircase& stair);

// What `stereoguide stairs` reports, computed from the truth (DESIGN.md "Command line"):
// endpoints in the left camera frame ordered by left-image u; step height; distance along the floor
// from the point under the camera to the baseline line, perpendicular to it (positive ahead);
// yaw from the camera's forward direction projected on the floor to the stair's normal pointing
// away from the robot (the stair's +x), counter-clockwise seen from above.
struct StairMeasurementTruth {
  Eigen::Vector3d endpoint_a_left, endpoint_b_left;  // ordered by left-image u (a first)
  double step_height_m = 0;
  double distance_m = 0;
  double yaw_deg = 0;
};
StairMeasurementTruth stair_measurement_truth(const Staircase& stair, const BrownCamera& left,
                                              const Eigen::Isometry3d& T_world_left);

// The four sharp corners of a plate's front face (z = 0 in the plate frame), where its straight
// edges meet — what paper B aligns (METHODS B3); with rounded corners the printed outline passes
// inside them. Order: bottom-left (0, 0), bottom-right (w, 0), top-right (w, h), top-left (0, h).
std::vector<Eigen::Vector3d> plate_corners_world(const Plate& plate);

// A sphere seen by a camera: the projection of its centre and the centre of its silhouette. The
// silhouette of a sphere under a pinhole is the conic xᵀ A x = 0 on the normalised plane z = 1,
// A = C Cᵀ − (|C|² − r²) I (C: centre in the camera frame), an ellipse whose centre lies farther
// from the principal point than the projected centre when the sphere is off-axis.
struct SphereView {
  std::optional<Eigen::Vector2d> center_px;  // projection of the centre
  std::optional<Eigen::Vector2d>
      ellipse_center_px;  // pinhole silhouette ellipse centre, then distorted
  std::optional<Eigen::Vector2d>
      ellipse_axes_px;           // semi-axes (a ≥ b) of the pinhole ellipse (fx units)
  double ellipse_angle_rad = 0;  // major axis angle from the image u axis
  std::vector<Eigen::Vector2d> silhouette_px;  // 72 boundary points through the real lens
  bool fully_in_front = false;                 // the whole sphere is in front of the camera
};
SphereView sphere_view(const Sphere& sphere, const BrownCamera& camera,
                       const Eigen::Isometry3d& T_world_camera);

// truth.json: poses (T_world_left, T_world_right as 4×4 row-major arrays), and per primitive its
// parameters and key points in the world, in the left camera frame, and projected into both
// images with visibility. Keys: docs/scene-format.md.
nlohmann::json truth_json(const Scene& scene, const StereoRig& rig,
                          const Eigen::Isometry3d& T_world_left);
void write_truth_json(const std::filesystem::path& path, const Scene& scene, const StereoRig& rig,
                      const Eigen::Isometry3d& T_world_left);

}  // namespace stereoguide::sim
