#pragma once
// Ideal (undistorted) pixels of distorted pixels inside a region, fast: exact undistortion at grid
// nodes `step` px apart, bilinear interpolation between them (error ≈ step²/8 · |∂²q_ideal/∂q²|,
// ~0.1–0.2 px at 32 px on the humanoid lenses), then one Newton step on distort(x) = x_d, which
// squares the (normalised) error: below 1e-4 px. Points whose cell has an undefined node, or whose
// interpolated start is far off, fall back to the exact iterative undistortion. Used for the edge
// points of the stair stages (stairs/contrast_edges.hpp). Pixels: docs/conventions.md.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "stereoguide/camera/brown_camera.hpp"

namespace stereoguide::stairs {

class RegionUndistorter {
 public:
  // Keeps a reference to `cam`, which must outlive the undistorter.
  RegionUndistorter(const BrownCamera& cam, const cv::Rect& region, int step = 32);

  // The ideal pixel of a distorted pixel (inside the region or not); nullopt where the exact
  // undistortion fails.
  std::optional<Eigen::Vector2d> ideal_px(const Eigen::Vector2d& q_px) const;

 private:
  const BrownCamera& cam_;
  cv::Rect region_;
  int step_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::optional<Eigen::Vector2d>> nodes_;
};

}  // namespace stereoguide::stairs
