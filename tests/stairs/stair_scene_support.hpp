#pragma once
// Rendered stair scenes for the stairs tests: a random humanoid head per issue 4's accuracy
// section (height 1.4–1.7 m, pitch 20–35°, baseline 6–12 cm, focal 500–750 px, distortion on,
// 1.5 grey-level noise), seeded.
#include <cstdint>
#include <random>

#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/truth.hpp"

namespace stereoguide::testing {

struct HeadSample {
  StereoRig rig;  // with its exact ground plane
  Eigen::Isometry3d T_world_left;
};

inline HeadSample random_head(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  HeadSample h;
  const double f = U(500, 750);
  const double k1_scale_left = U(0.5, 2.0);
  const double k1_scale_right = U(0.5, 2.0);
  const double b = U(0.06, 0.12);
  h.rig = sim::humanoid_head_rig(f, k1_scale_left, k1_scale_right, b);
  h.T_world_left = sim::humanoid_head_pose(U(1.4, 1.7), U(20, 35));
  h.rig.ground = sim::ground_plane_in_camera(h.T_world_left);
  return h;
}

// The default humanoid head (the demo's rig) at a given height and pitch, with its exact floor.
inline HeadSample default_head(double height_m = 1.6, double pitch_down_deg = 28.0) {
  HeadSample h;
  h.rig = sim::humanoid_head_rig();
  h.T_world_left = sim::humanoid_head_pose(height_m, pitch_down_deg);
  h.rig.ground = sim::ground_plane_in_camera(h.T_world_left);
  return h;
}

// The same ranges, but with one of `kLenses` fixed lens sets (focal 500, 583, 667, 750 px, each
// with its own distortion scale per camera) and random height, pitch and baseline: scenes that
// share a lens share the renderer's cached ray table, so many scenes render in little time while
// the focal range is still covered end to end.
constexpr int kLenses = 4;
inline HeadSample random_head_for_lens(std::uint64_t seed, int lens) {
  std::mt19937_64 rng(seed);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  HeadSample h;
  const int k = ((lens % kLenses) + kLenses) % kLenses;
  const double k1_scale_left[kLenses] = {0.5, 1.0, 1.5, 2.0},
               k1_scale_right[kLenses] = {1.6, 0.7, 2.0, 1.1};
  const double b = U(0.06, 0.12);
  h.rig = sim::humanoid_head_rig(500.0 + 250.0 * k / (kLenses - 1), k1_scale_left[k],
                                 k1_scale_right[k], b);
  h.T_world_left = sim::humanoid_head_pose(U(1.4, 1.7), U(20, 35));
  h.rig.ground = sim::ground_plane_in_camera(h.T_world_left);
  return h;
}

inline sim::StereoImages render(const sim::Scene& scene, const HeadSample& h, std::uint64_t seed) {
  auto o = sim::default_render_options(seed);
  o.noise_sigma = 1.5;
  return sim::render_stereo(scene, h.rig, h.T_world_left, o);
}

}  // namespace stereoguide::testing

#include "stereoguide/features/line_fit.hpp"

namespace stereoguide::testing {

// The ideal-pixel (undistorted) left-image line through two world points, as a RefinedLine with
// the given 1σ of offset and angle: what a perfect line fit of that edge would return.
inline features::RefinedLine true_line_ideal(const HeadSample& h, const Eigen::Vector3d& a_world,
                                             const Eigen::Vector3d& b_world,
                                             double sigma_offset_px = 0.05,
                                             double sigma_angle_rad = 1e-4) {
  const Eigen::Isometry3d T_left_world = h.T_world_left.inverse();
  auto ideal = [&](const Eigen::Vector3d& p_world) {
    const Eigen::Vector3d p = T_left_world * p_world;
    return h.rig.left.normalized_to_pixel(p.head<2>() / p.z());
  };
  const Eigen::Vector2d qa = ideal(a_world), qb = ideal(b_world);
  features::RefinedLine L;
  L.centroid = 0.5 * (qa + qb);
  L.direction = (qb - qa).normalized();
  L.normal = Eigen::Vector2d(L.direction.y(), -L.direction.x());  // direction = (−n_y, n_x)
  L.offset_px = L.normal.dot(L.centroid);
  L.t_min = -0.5 * (qb - qa).norm();
  L.t_max = 0.5 * (qb - qa).norm();
  L.inliers = 100;
  L.sigma_offset_px = sigma_offset_px;
  L.sigma_angle_rad = sigma_angle_rad;
  return L;
}

}  // namespace stereoguide::testing
