#pragma once
// Rendered ball scenes for the ball tests (issue 5's accuracy targets): the humanoid head rig with
// a 10 cm baseline, 640×480, f ≈ 600 px, mild distortion; the left camera 1.0 m above the floor,
// pitched down 5°; a red ball (radius 0.05 m unless stated) on the floor; floor texture, wall.
#include <cmath>
#include <numbers>

#include "stereoguide/geometry/poses.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/truth.hpp"

namespace stereoguide::ball::testing {

inline StereoRig ball_test_rig() {
  StereoRig rig = sim::humanoid_head_rig();
  Eigen::Isometry3d T_left_right = rig.T_left_right();
  T_left_right.translation() = Eigen::Vector3d(0.10, 0, 0);
  rig.T_right_left = T_left_right.inverse();
  return rig;
}

inline Eigen::Isometry3d ball_test_pose() {
  return T_world_camera_from_angles(Eigen::Vector3d(0, 0.05, 1.0), 0.0,
                                    5.0 * std::numbers::pi / 180.0);
}

inline sim::Scene ball_scene(const Eigen::Vector3d& ball_world, double radius_m = 0.05) {
  sim::Scene scene;
  scene.wall = sim::Wall{};
  sim::Sphere s;
  s.center_world = ball_world;
  s.radius_m = radius_m;
  scene.spheres.push_back(s);
  return scene;
}

// A point on the floor-level ball path at `distance_m` from the left camera, at bearing
// `bearing_rad` (left positive) — the ball's centre at height radius_m.
inline Eigen::Vector3d ball_at_distance(double distance_m, double bearing_rad,
                                        double radius_m = 0.05) {
  const Eigen::Vector3d cam = ball_test_pose().translation();
  const double dz = radius_m - cam.z();
  const double horiz = std::sqrt(std::max(0.0, distance_m * distance_m - dz * dz));
  return {cam.x() + horiz * std::cos(bearing_rad), cam.y() + horiz * std::sin(bearing_rad),
          radius_m};
}

// Ball centre in the world at `distance_m` from the left camera centre along the direction with
// image-plane angles (azimuth right, elevation down) in radians — anywhere in the field of view.
inline Eigen::Vector3d ball_in_view(double distance_m, double azimuth_rad, double elevation_rad) {
  const Eigen::Vector3d dir =
      Eigen::Vector3d(std::tan(azimuth_rad), std::tan(elevation_rad), 1.0).normalized();
  return ball_test_pose() * (distance_m * dir);
}

// Renders only the neighbourhood of the spheres (margin_px around their silhouettes, each camera
// its own region); the rest of the image is the scene background. 20–50× faster than full frames.
inline sim::StereoImages render_around_spheres(const sim::Scene& scene, const StereoRig& rig,
                                               const Eigen::Isometry3d& T_world_left,
                                               sim::RenderOptions options, int margin_px = 30) {
  auto roi_for = [&](const BrownCamera& cam, const Eigen::Isometry3d& T_world_cam) {
    cv::Rect box;
    for (const auto& s : scene.spheres) {
      const auto view = sim::sphere_view(s, cam, T_world_cam);
      for (const auto& q : view.silhouette_px) {
        const cv::Rect p(static_cast<int>(q.x()) - margin_px, static_cast<int>(q.y()) - margin_px,
                         2 * margin_px, 2 * margin_px);
        box = box.area() == 0 ? p : (box | p);
      }
    }
    for (const auto& b : scene.boxes) {  // boxes: a generous square around their centre
      const auto q = cam.project_if_in_front(T_world_cam.inverse() * b.T_world_box.translation());
      if (!q) continue;
      const int half = 70;
      const cv::Rect p(static_cast<int>(q->x()) - half, static_cast<int>(q->y()) - half, 2 * half,
                       2 * half);
      box = box.area() == 0 ? p : (box | p);
    }
    if (box.area() == 0) box = cv::Rect(0, 0, 8, 8);
    return box;
  };
  const Eigen::Isometry3d T_world_right = T_world_left * rig.T_left_right();
  sim::StereoImages out;
  options.roi = roi_for(rig.left, T_world_left);
  out.left = sim::render_view(scene, rig.left, T_world_left, options);
  options.roi = roi_for(rig.right, T_world_right);
  options.seed += 1;
  out.right = sim::render_view(scene, rig.right, T_world_right, options);
  return out;
}

inline sim::RenderOptions ball_render_options(std::uint64_t seed) {
  sim::RenderOptions o;
  o.supersample = 3;
  o.noise_sigma = 2.0;
  o.blur_sigma_px = 0.5;
  o.seed = seed;
  return o;
}

}  // namespace stereoguide::ball::testing
