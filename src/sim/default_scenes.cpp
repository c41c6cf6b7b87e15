#include "stereoguide/sim/default_scenes.hpp"

#include <cmath>
#include <numbers>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/geometry/poses.hpp"

namespace stereoguide::sim {

namespace {
constexpr double kBaseline_m = 0.09;
}  // namespace

StereoRig humanoid_head_rig() {
  StereoRig rig;
  BrownCamera left;
  left.width = 640;
  left.height = 480;
  left.fx = 600.0;
  left.fy = 600.0;
  left.cx = 319.5;
  left.cy = 239.5;
  left.model = DistortionModel::k5;
  left.dist = {-0.05, 0.01, 0.0004, -0.0003, 0.0, 0, 0, 0};
  BrownCamera right = left;
  right.fx = 602.0;
  right.fy = 601.0;
  right.cx = 322.0;
  right.cy = 238.0;
  right.dist = {-0.045, 0.008, -0.0002, 0.0003, 0.0, 0, 0, 0};
  rig.left = left;
  rig.right = right;
  // The right camera sits baseline_m to the left camera's +x, turned in by 0.3° (about its y axis)
  // and rolled by 0.1°: T_left_right, then stored inverted as T_right_left (X_r = R X_l + T).
  Eigen::Isometry3d T_left_right = Eigen::Isometry3d::Identity();
  T_left_right.linear() = (Eigen::AngleAxisd(-0.3 * kDeg, Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(0.1 * kDeg, Eigen::Vector3d::UnitZ()))
                              .toRotationMatrix();
  T_left_right.translation() = Eigen::Vector3d(kBaseline_m, 0, 0);
  rig.T_right_left = T_left_right.inverse();
  return rig;
}

StereoRig humanoid_head_rig(double focal_px, double k1_scale_left, double k1_scale_right,
                            double baseline_m) {
  StereoRig rig = humanoid_head_rig();
  const double scale = focal_px / rig.left.fx;
  for (BrownCamera* c : {&rig.left, &rig.right}) {
    c->fx *= scale;
    c->fy *= scale;
  }
  rig.left.dist[0] *= k1_scale_left;
  rig.right.dist[0] *= k1_scale_right;
  rig.T_right_left.translation() *= baseline_m / rig.T_right_left.translation().norm();
  return rig;
}

Eigen::Isometry3d humanoid_head_pose(double height_m, double pitch_down_deg) {
  return T_world_camera_from_angles(Eigen::Vector3d(0, 0.5 * kBaseline_m, height_m), 0.0,
                                    pitch_down_deg * kDeg);
}

GroundPlane ground_plane_in_camera(const Eigen::Isometry3d& T_world_left) {
  // Floor z_world = 0 with upward normal e_z: in the camera, n = R_left_world e_z and
  // n·X + d = 0 with d = height of the camera centre above the floor.
  GroundPlane g;
  g.normal_left = T_world_left.linear().transpose() * Eigen::Vector3d::UnitZ();
  g.d_m = T_world_left.translation().z();
  return g;
}

Scene default_stair_scene(double distance_m, double yaw_deg, int steps) {
  Scene scene;
  scene.wall = Wall{};
  Staircase stair;
  stair.steps = steps;
  stair.rise_m = 0.10;
  stair.tread_m = 0.25;
  stair.width_m = 0.80;
  stair.top_depth_m = 0.40;
  stair.T_world_stair = Eigen::Isometry3d::Identity();
  stair.T_world_stair.translation() = Eigen::Vector3d(distance_m, 0, 0);
  stair.T_world_stair.linear() =
      Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  scene.stairs.push_back(stair);
  Sphere ball;
  ball.radius_m = 0.10;
  ball.center_world = Eigen::Vector3d(0.75 * distance_m, -0.55, ball.radius_m);
  scene.spheres.push_back(ball);
  return scene;
}

RenderOptions default_render_options(std::uint64_t seed) {
  RenderOptions o;
  o.supersample = 2;
  o.noise_sigma = 1.0;
  o.blur_sigma_px = 0.5;
  o.seed = seed;
  return o;
}

std::vector<CalibrationView> default_chessboard_views(const Chessboard& board, int count) {
  const StereoRig rig = humanoid_head_rig();
  const Eigen::Isometry3d T_world_left = humanoid_head_pose();
  const Eigen::Vector3d center_board((board.cols - 1) * board.square_m / 2,
                                     (board.rows - 1) * board.square_m / 2, 0);
  std::vector<CalibrationView> views;
  // A deterministic sweep over distance, tilt and image position; candidates whose corners leave
  // either image (with a 12 px margin for the corner search window) are skipped.
  for (int k = 0; static_cast<int>(views.size()) < count && k < 40 * count; ++k) {
    const double phase = 2.399963 * k;  // golden angle: spreads the samples evenly
    const double distance_m = 0.55 + 0.40 * std::fmod(0.5 + 0.618034 * k, 1.0);
    const double tilt_x = 30.0 * std::sin(phase) * kDeg,
                 tilt_y = 30.0 * std::cos(1.3 * phase) * kDeg;
    const double spin = 8.0 * std::sin(0.7 * phase) * kDeg;
    const double shift = 0.12 * distance_m;
    Eigen::Isometry3d T_left_board = Eigen::Isometry3d::Identity();
    T_left_board.linear() = (Eigen::AngleAxisd(tilt_x, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(tilt_y, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
    const Eigen::Vector3d center_left(shift * std::cos(1.7 * phase) + 0.045,
                                      0.8 * shift * std::sin(1.1 * phase), distance_m);
    T_left_board.translation() = center_left - T_left_board.linear() * center_board;
    bool inside = true;
    const Eigen::Isometry3d T_right_board = rig.T_right_left * T_left_board;
    for (int r = 0; r < board.rows && inside; ++r) {
      for (int c = 0; c < board.cols && inside; ++c) {
        const Eigen::Vector3d p_board(c * board.square_m, r * board.square_m, 0);
        const auto q_left = rig.left.project_if_in_front(T_left_board * p_board);
        const auto q_right = rig.right.project_if_in_front(T_right_board * p_board);
        if (!q_left || !rig.left.contains(*q_left, 12.0) || !q_right ||
            !rig.right.contains(*q_right, 12.0))
          inside = false;
      }
    }
    if (!inside) continue;
    CalibrationView view;
    view.scene.floor.enabled = false;
    view.scene.background_rgb = Eigen::Vector3d(0.5, 0.5, 0.5);
    view.scene.lighting.ambient = 0.75;
    view.scene.lighting.diffuse = 0.25;
    Chessboard b = board;
    b.T_world_board = T_world_left * T_left_board;
    view.scene.chessboards.push_back(b);
    view.T_world_left = T_world_left;
    view.T_left_board = T_left_board;
    views.push_back(view);
  }
  return views;
}

}  // namespace stereoguide::sim
