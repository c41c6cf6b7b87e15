#pragma once
// Ray-casting renderer (issue 2). Each pixel's supersample positions are undistorted through the
// camera model, so straight edges bend exactly as the lens bends them. Lambert shading with
// ambient light, optional Gaussian blur, additive Gaussian noise, 8-bit BGR output; deterministic
// for a given seed.
#include <cstdint>
#include <optional>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stereoguide/camera/brown_camera.hpp"
#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/sim/scene.hpp"

namespace stereoguide::sim {

struct RenderOptions {
  int supersample = 2;        // n × n samples per pixel
  double noise_sigma = 0.0;   // grey levels (0–255 scale), Gaussian, per channel
  double blur_sigma_px = 0.0; // optical blur before noise
  std::uint64_t seed = 0;     // noise seed
  std::optional<cv::Rect> roi; // render only this region (the rest is background); for speed
};

struct StereoImages {
  cv::Mat left;   // CV_8UC3, BGR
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

// T_world_camera maps camera-frame points (OpenCV axes) to the world.
cv::Mat render_view(const Scene& scene, const BrownCamera& camera, const Eigen::Isometry3d& T_world_camera,
                    const RenderOptions& options = {});

// Left and right views; the right camera's pose is T_world_left · T_left_right. The right image
// uses seed + 1 so the two noise fields are independent.
StereoImages render_stereo(const Scene& scene, const StereoRig& rig, const Eigen::Isometry3d& T_world_left,
                           const RenderOptions& options = {});

}  // namespace stereoguide::sim
