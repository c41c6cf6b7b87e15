#pragma once
// Internal to sim: per-camera tables of sample rays. Undistorting every supersample position is
// the expensive part of a render (Newton iterations per sample), and many frames are rendered
// from the same camera, so the full-image table is cached, keyed on every camera parameter and
// the supersampling factor. Thread-safe; least recently used tables are evicted beyond a budget.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "stereoguide/camera/brown_camera.hpp"

namespace stereoguide::sim::detail {

struct RayTable {
  cv::Rect region;  // pixels covered (the full image for cached tables)
  int supersample = 1;
  // Unit ray directions in the camera frame, n² per pixel, row-major over the region, samples
  // row-major inside the pixel. valid[i] = 0 where the lens model has no inverse (never in the
  // image of a real lens); such samples see the background.
  std::vector<Eigen::Vector3f> direction_camera;
  std::vector<std::uint8_t> valid;
  // For culling (PreparedScene::shade_batch): each row of the region in segments of
  // kConeWidth pixels (the last one shorter), the cone that holds the segment's valid rays: unit
  // axis and the largest angle to it, in the camera frame (half_angle_rad < 0: no valid ray).
  static constexpr int kConeWidth = 16;
  struct Cone {
    Eigen::Vector3d axis_camera = Eigen::Vector3d::UnitZ();
    double half_angle_rad = -1;
  };
  int cones_per_row = 0;
  std::vector<Cone> cones;
};

// Sample s = (i, j), i, j ∈ [0, n): offset ((j n + i + ½)/n² − ½, (i n + j + ½)/n² − ½) from the
// pixel centre, pixel (0, 0) being the centre of the top-left pixel (docs/conventions.md). This
// "n-rooks" stratified pattern puts one sample in each of the n × n cells (as a plain grid does)
// but gives every sample its own column and row, so an edge near the image axes is resolved in
// n² + 1 coverage levels instead of n + 1 (a plain grid biases sub-pixel corner positions).
std::shared_ptr<const RayTable> compute_ray_table(const BrownCamera& camera, int supersample,
                                                  const cv::Rect& region);

// The cached full-image table (computed on first use).
std::shared_ptr<const RayTable> cached_ray_table(const BrownCamera& camera, int supersample);
// The cached table if present, without computing it.
std::shared_ptr<const RayTable> find_cached_ray_table(const BrownCamera& camera, int supersample);

}  // namespace stereoguide::sim::detail
