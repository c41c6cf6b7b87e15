#include "stereoguide/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "ray_caster.hpp"
#include "ray_table.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::sim {

namespace {

// Noise seed of image row r: a SplitMix64 step over (seed, r), so every row has its own stream and
// an ROI render reproduces the full render's noise exactly.
std::uint64_t row_seed(std::uint64_t seed, int row) {
  std::uint64_t z =
      seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(row) + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return z == 0 ? 1 : z;  // cv::RNG treats state 0 specially
}

// Renders `region` (in image pixels) into a CV_32FC3 BGR image on the 0–255 scale.
cv::Mat render_region(const Scene& scene, const BrownCamera& camera,
                      const Eigen::Isometry3d& T_world_camera, int n, const cv::Rect& region) {
  // A cached full-image table when there is one, or when most of the image is wanted; a small ROI
  // from an uncached camera (a zoom that changes every frame) gets rays for the ROI alone.
  std::shared_ptr<const detail::RayTable> table = detail::find_cached_ray_table(camera, n);
  if (!table) {
    const bool small = static_cast<double>(region.area()) < 0.25 * camera.width * camera.height;
    table =
        small ? detail::compute_ray_table(camera, n, region) : detail::cached_ray_table(camera, n);
  }
  const detail::PreparedScene prepared(scene, T_world_camera.translation());
  const Eigen::Matrix3d R = T_world_camera.linear();
  const int nn = n * n;
  const double inv_nn = 255.0 / nn;
  const Eigen::Vector3d background = scene.background_rgb;
  cv::Mat out(region.size(), CV_32FC3);
  detail::ShadeCache cache;
  // Batches of rays: one segment of a table row (RayTable::kConeWidth pixels) at a time, its rays
  // in the world frame shaded together (objects outside the segment's cone are not tested), then
  // averaged per pixel in sample order (so the sums are the ones of one ray at a time).
  const int seg = detail::RayTable::kConeWidth;
  const std::size_t max_samples = static_cast<std::size_t>(seg) * static_cast<std::size_t>(nn);
  std::vector<Eigen::Vector3d> directions(max_samples), rgb(max_samples), segment_rgb(max_samples);
  std::vector<std::uint32_t> traced;
  traced.reserve(max_samples);
  const int tx0 = table->region.x;
  for (int v = region.y; v < region.y + region.height; ++v) {
    auto* row = out.ptr<cv::Vec3f>(v - region.y);
    const int tv = v - table->region.y;
    for (int u0 = region.x; u0 < region.x + region.width;) {
      const int c = (u0 - tx0) / seg;
      const int u1 = std::min(region.x + region.width, tx0 + (c + 1) * seg);
      const std::size_t first =
          (static_cast<std::size_t>(tv) * static_cast<std::size_t>(table->region.width) +
           static_cast<std::size_t>(u0 - tx0)) *
          static_cast<std::size_t>(nn);
      const std::size_t samples = static_cast<std::size_t>(u1 - u0) * static_cast<std::size_t>(nn);
      const detail::RayTable::Cone& cone_camera =
          table->cones[static_cast<std::size_t>(tv) *
                           static_cast<std::size_t>(table->cones_per_row) +
                       static_cast<std::size_t>(c)];
      // Gathered sample-major (every pixel's sample 0, then sample 1, …): consecutive rays then
      // run along one sub-row, so they mostly share the texture cell of the previous ray.
      traced.clear();
      const std::size_t pixels = static_cast<std::size_t>(u1 - u0);
      for (std::size_t s = 0; s < static_cast<std::size_t>(nn); ++s) {
        for (std::size_t p = 0; p < pixels; ++p) {
          const std::size_t k = p * static_cast<std::size_t>(nn) + s;
          if (!table->valid[first + k]) continue;
          directions[traced.size()] = R * table->direction_camera[first + k].cast<double>();
          traced.push_back(static_cast<std::uint32_t>(k));
        }
      }
      if (!traced.empty()) {
        const detail::RayCone cone{R * cone_camera.axis_camera, cone_camera.half_angle_rad};
        prepared.shade_batch(directions.data(), traced.size(), rgb.data(), cache, &cone);
      }
      if (traced.size() < samples)
        std::fill(segment_rgb.begin(), segment_rgb.begin() + static_cast<std::ptrdiff_t>(samples),
                  background);
      for (std::size_t j = 0; j < traced.size(); ++j) segment_rgb[traced[j]] = rgb[j];
      for (int u = u0; u < u1; ++u) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        const std::size_t base = static_cast<std::size_t>(u - u0) * static_cast<std::size_t>(nn);
        for (int s = 0; s < nn; ++s) sum += segment_rgb[base + static_cast<std::size_t>(s)];
        row[u - region.x] =
            cv::Vec3f(static_cast<float>(sum.z() * inv_nn), static_cast<float>(sum.y() * inv_nn),
                      static_cast<float>(sum.x() * inv_nn));
      }
      u0 = u1;
    }
  }
  return out;
}

}  // namespace

std::optional<RayHit> cast_ray(const Scene& scene, const Eigen::Vector3d& origin_world,
                               const Eigen::Vector3d& direction_world) {
  SG_EXPECTS(direction_world.norm() > 0);
  const detail::PreparedScene prepared(scene, origin_world);
  return prepared.hit(direction_world.normalized());
}

cv::Mat render_view(const Scene& scene, const BrownCamera& camera,
                    const Eigen::Isometry3d& T_world_camera, const RenderOptions& options) {
  SG_EXPECTS(camera.width > 0 && camera.height > 0);
  SG_EXPECTS(options.supersample >= 1);
  SG_EXPECTS(options.noise_sigma >= 0 && options.blur_sigma_px >= 0);
  const cv::Rect full(0, 0, camera.width, camera.height);
  const cv::Rect roi = options.roi ? (*options.roi & full) : full;
  const cv::Scalar background(255.0 * scene.background_rgb.z(), 255.0 * scene.background_rgb.y(),
                              255.0 * scene.background_rgb.x());
  cv::Mat image(camera.height, camera.width, CV_8UC3);
  if (roi.area() < full.area()) {
    cv::Mat bg;
    cv::Mat(1, 1, CV_64FC3, background).convertTo(bg, CV_8UC3);
    image.setTo(bg.at<cv::Vec3b>(0, 0));
  }
  if (roi.empty()) return image;

  // The blur needs the neighbourhood of the ROI: render a margin of the kernel radius (OpenCV's
  // float kernel spans ±4σ) so the ROI matches the full render.
  const int margin =
      options.blur_sigma_px > 0 ? static_cast<int>(std::ceil(4 * options.blur_sigma_px)) + 2 : 0;
  const cv::Rect region =
      cv::Rect(roi.x - margin, roi.y - margin, roi.width + 2 * margin, roi.height + 2 * margin) &
      full;
  cv::Mat linear = render_region(scene, camera, T_world_camera, options.supersample, region);
  if (options.blur_sigma_px > 0) {
    cv::GaussianBlur(linear, linear, cv::Size(0, 0), options.blur_sigma_px, options.blur_sigma_px,
                     cv::BORDER_REFLECT_101);
  }
  const cv::Rect inner(roi.x - region.x, roi.y - region.y, roi.width, roi.height);
  cv::Mat roi_linear = linear(inner);
  if (options.noise_sigma > 0) {
    cv::Mat row_noise(1, camera.width, CV_32FC3);
    for (int v = roi.y; v < roi.y + roi.height; ++v) {
      cv::RNG rng(row_seed(options.seed, v));
      rng.fill(row_noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
      cv::Mat dst = roi_linear.row(v - roi.y);
      dst += row_noise.colRange(roi.x, roi.x + roi.width);
    }
  }
  roi_linear.convertTo(image(roi), CV_8UC3);  // rounds to nearest and saturates to [0, 255]
  return image;
}

StereoImages render_stereo(const Scene& scene, const StereoRig& rig,
                           const Eigen::Isometry3d& T_world_left, const RenderOptions& options) {
  StereoImages images;
  images.left = render_view(scene, rig.left, T_world_left, options);
  RenderOptions right_options = options;
  right_options.seed = options.seed + 1;
  images.right = render_view(scene, rig.right, T_world_left * rig.T_left_right(), right_options);
  return images;
}

}  // namespace stereoguide::sim
