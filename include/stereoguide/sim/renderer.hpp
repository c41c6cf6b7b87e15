#pragma once
// Ray-casting renderer (issue 2). Each pixel's supersample positions are undistorted through the
// camera model, so straight edges bend exactly as the lens bends them. Lambert shading with
// ambient light, optional Gaussian blur, additive Gaussian noise, 8-bit BGR output; deterministic
// for a given seed.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>

#include "stereoguide/camera/brown_camera.hpp"
#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/sim/scene.hpp"

namespace stereoguide::sim {

// Image formation (implementation: src/sim/renderer.cpp):
//   pixel = mean over n × n samples of shade(ray(q_s)),
//   q_s = (u + (j n + i + ½)/n² − ½, v + (i n + j + ½)/n² − ½), i, j ∈ [0, n)  (one sample per cell
//   of the n × n grid, each in its own sub-row and sub-column: edges resolve in n² + 1 levels)
//   shade = albedo · (ambient + diffuse · max(0, n·l))   (linear, no gamma; 1.0 ↦ 255)
// then optional Gaussian blur (σ = blur_sigma_px), additive Gaussian noise (σ = noise_sigma grey
// levels, independent per channel, row r of the image seeded from (seed, r) so an ROI render has
// the same noise as the full render), rounding and clamping to 8 bits. The ray of a sample is
// camera.unproject(q_s) (distortion inverted exactly), cached per camera (see
// clear_ray_table_cache).
struct RenderOptions {
  int supersample = 2;          // n × n samples per pixel
  double noise_sigma = 0.0;     // grey levels (0–255 scale), Gaussian, per channel
  double blur_sigma_px = 0.0;   // optical blur before noise
  std::uint64_t seed = 0;       // noise seed
  std::optional<cv::Rect> roi;  // render only this region (the rest is background); for speed
};

struct StereoImages {
  cv::Mat left;  // CV_8UC3, BGR
  cv::Mat right;
};

// What a ray hits first: distance along the (unit) ray, the surface normal, and which primitive.
struct RayHit {
  double distance_m = 0;
  Eigen::Vector3d point_world;
  Eigen::Vector3d normal_world;
  Eigen::Vector3d albedo_rgb;
};
std::optional<RayHit> cast_ray(const Scene& scene, const Eigen::Vector3d& origin_world,
                               const Eigen::Vector3d& direction_world);

// Renders and its ray tables are thread-safe: several threads may render at once.
// T_world_camera maps camera-frame points (OpenCV axes) to the world.
cv::Mat render_view(const Scene& scene, const BrownCamera& camera,
                    const Eigen::Isometry3d& T_world_camera, const RenderOptions& options = {});

// Left and right views; the right camera's pose is T_world_left · T_left_right. The right image
// uses seed + 1 so the two noise fields are independent.
StereoImages render_stereo(const Scene& scene, const StereoRig& rig,
                           const Eigen::Isometry3d& T_world_left,
                           const RenderOptions& options = {});

// The per-camera ray tables are cached (keyed on every camera parameter and the supersampling);
// these let tests and long-running processes inspect and drop the cache.
void clear_ray_table_cache();
std::size_t ray_table_cache_entries();

}  // namespace stereoguide::sim
