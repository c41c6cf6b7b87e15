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
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(row) + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return z == 0 ? 1 : z;  // cv::RNG treats state 0 specially
}

// Renders `region` (in image pixels) into a CV_32FC3 BGR image on the 0–255 scale.
cv::Mat render_region(const Scene& scene, const BrownCamera& camera, const Eigen::Isometry3d& T_world_camera,
                      int n, const cv::Rect& region) {
  // A cached full-image table when there is one, or when most of the image is wanted; a small ROI
  // from an uncached camera (a zoom that changes every frame) gets rays for the ROI alone.
  std::shared_ptr<const detail::RayTable> table = detail::find_cached_ray_table(camera, n);
  if (!table) {
    const bool small = static_cast<double>(region.area()) < 0.25 * camera.width * camera.height;
    table = small ? detail::compute_ray_table(camera, n, region) : detail::cached_ray_table(camera, n);
  }
  const detail::PreparedScene prepared(scene, T_world_camera.translation());
  const Eigen::Matrix3d R = T_world_camera.linear();
  const int nn = n * n;
  const double inv_nn = 255.0 / nn;
  const Eigen::Vector3d background = scene.background_rgb;
  cv::Mat out(region.size(), CV_32FC3);
  for (int v = region.y; v < region.y + region.height; ++v) {
    auto* row = out.ptr<cv::Vec3f>(v - region.y);
    for (int u = region.x; u < region.x + region.width; ++u) {
      const std::size_t base =
          (static_cast<std::size_t>(v - table->region.y) * static_cast<std::size_t>(table->region.width) +
           static_cast<std::size_t>(u - table->region.x)) *
          static_cast<std::size_t>(nn);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int s = 0; s < nn; ++s) {
        if (!table->valid[base + static_cast<std::size_t>(s)]) {
          sum += background;
          continue;
        }
        const Eigen::Vector3d d = R * table->direction_camera[base + static_cast<std::size_t>(s)].cast<double>();
        sum += prepared.shade(d);
      }
      row[u - region.x] = cv::Vec3f(static_cast<float>(sum.z() * inv_nn), static_cast<float>(sum.y() * inv_nn),
                                    static_cast<float>(sum.x() * inv_nn));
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

cv::Mat render_view(const Scene& scene, const BrownCamera& camera, const Eigen::Isometry3d& T_world_camera,
                    const RenderOptions& options) {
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
  const int margin = options.blur_sigma_px > 0 ? static_cast<int>(std::ceil(4 * options.blur_sigma_px)) + 2 : 0;
  const cv::Rect region = cv::Rect(roi.x - margin, roi.y - margin, roi.width + 2 * margin, roi.height + 2 * margin) & full;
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

StereoImages render_stereo(const Scene& scene, const StereoRig& rig, const Eigen::Isometry3d& T_world_left,
                           const RenderOptions& options) {
  StereoImages images;
  images.left = render_view(scene, rig.left, T_world_left, options);
  RenderOptions right_options = options;
  right_options.seed = options.seed + 1;
  images.right = render_view(scene, rig.right, T_world_left * rig.T_left_right(), right_options);
  return images;
}

}  // namespace stereoguide::sim
