#include "stereoguide/stairs/region_undistorter.hpp"

#include <cmath>

#include "stereoguide/stairs/stair_geometry.hpp"

namespace stereoguide::stairs {

RegionUndistorter::RegionUndistorter(const BrownCamera& cam, const cv::Rect& region, int step)
    : cam_(cam), region_(region), step_(step) {
  nx_ = region.width / step + 2;
  ny_ = region.height / step + 2;
  nodes_.resize(static_cast<std::size_t>(nx_ * ny_));
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i)
      nodes_[static_cast<std::size_t>(j * nx_ + i)] =
          cam.undistort(cam.pixel_to_normalized({region.x + i * step, region.y + j * step}));
}

std::optional<Eigen::Vector2d> RegionUndistorter::ideal_px(const Eigen::Vector2d& q_px) const {
  const Eigen::Vector2d xd = cam_.pixel_to_normalized(q_px);
  const double gx = (q_px.x() - region_.x) / step_, gy = (q_px.y() - region_.y) / step_;
  const int i = static_cast<int>(std::floor(gx)), j = static_cast<int>(std::floor(gy));
  if (i >= 0 && j >= 0 && i + 1 < nx_ && j + 1 < ny_) {
    const auto& n00 = nodes_[static_cast<std::size_t>(j * nx_ + i)];
    const auto& n10 = nodes_[static_cast<std::size_t>(j * nx_ + i + 1)];
    const auto& n01 = nodes_[static_cast<std::size_t>((j + 1) * nx_ + i)];
    const auto& n11 = nodes_[static_cast<std::size_t>((j + 1) * nx_ + i + 1)];
    if (n00 && n10 && n01 && n11) {
      const double a = gx - i, b = gy - j;
      Eigen::Vector2d x = (1 - b) * ((1 - a) * *n00 + a * *n10) + b * ((1 - a) * *n01 + a * *n11);
      Eigen::Matrix2d J;
      const Eigen::Vector2d f = cam_.distort(x, &J) - xd;
      if (f.norm() < 1e-3 && std::abs(J.determinant()) > 1e-12) {
        x -= J.inverse() * f;
        return cam_.normalized_to_pixel(x);
      }
    }
  }
  return to_ideal_px(cam_, q_px);
}

}  // namespace stereoguide::stairs
