#pragma once
// Embedded default scenes, shared by the demo, the tests and the experiments (no file needed).
// The numbers follow paper A's humanoid (METHODS A1, A5, A7): a head-mounted stereo pair about
// 1.6 m above the floor, pitched down toward a green stair about 2 m ahead, and a red ball.
#include <Eigen/Geometry>
#include <vector>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/scene.hpp"

namespace stereoguide::sim {

// 640×480, f ≈ 600 px, baseline 0.09 m, mild distortion (k1 = −0.05, k2 = 0.01, small tangential),
// the right camera slightly different (f 602/601 px, principal point shifted, 0.3° of toe-in/roll)
// as a real pair would be. No ground plane (it depends on the pose; see humanoid_head_ground()).
StereoRig humanoid_head_rig();
// The same pair with another lens and baseline (random heads over the issues' ranges): both
// cameras' focal lengths scaled so that the left one is focal_px, each camera's k1 scaled by its
// factor, the baseline set to baseline_m along the same direction.
StereoRig humanoid_head_rig(double focal_px, double k1_scale_left, double k1_scale_right,
                            double baseline_m);

// Left camera pose in the world for the head: at (0, baseline/2, height_m) so the rig's midpoint
// is above the world origin, heading +x, pitched down by pitch_down_deg.
Eigen::Isometry3d humanoid_head_pose(double height_m = 1.6, double pitch_down_deg = 28.0);

// The ground plane in the left camera frame for a left-camera pose (n·X + d = 0, n toward the
// camera, d = camera height): exact truth for `stereoguide ground` and the rig file.
GroundPlane ground_plane_in_camera(const Eigen::Isometry3d& T_world_left);

// Floor (noise texture), a wall 8 m ahead, a green `steps`-step stair whose first riser is
// `distance_m` ahead of the origin (rise 0.10 m, tread 0.25 m, width 0.8 m), yawed by yaw_deg about
// the riser's midpoint, and a red ball (radius 0.1 m) on the floor to the right in front of it.
Scene default_stair_scene(double distance_m = 2.0, double yaw_deg = 0.0, int steps = 3);

// Rendering options of the defaults: 2×2 supersampling, noise σ = 1 grey level, light blur.
RenderOptions default_render_options(std::uint64_t seed = 0);

// A board-only scene for calibration: the board in front of a plain background, no floor.
struct CalibrationView {
  Scene scene;
  Eigen::Isometry3d T_world_left;  // left camera pose (world = board's surroundings)
  Eigen::Isometry3d T_left_board;  // truth: board pose in the left camera frame
};
// `count` views of `board` at 0.55–0.95 m with tilts up to ±30° about both board axes and shifts so
// the board covers different image regions; all inner corners stay inside both images of
// humanoid_head_rig(). Deterministic.
std::vector<CalibrationView> default_chessboard_views(const Chessboard& board = {}, int count = 12);

}  // namespace stereoguide::sim
