#pragma once
// Gaussian smoothing + Canny edges restricted to a region (METHODS A4, paper A §III.D), and
// sub-pixel edge points along the gradient. Pixels: docs/conventions.md (pixel (0, 0) is the
// centre of the top-left pixel).
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace stereoguide::features {

struct EdgeOptions {
  double gaussian_sigma_px = 1.0;  // smoothing before Canny (0 = none)
  double canny_low = 20;           // hysteresis thresholds on the Sobel L2 gradient (grey levels)
  double canny_high = 50;
};

// Canny edge map (CV_8U, 255 on edges) of the whole image size, with edges only inside `region`
// (clipped to the image). The smoothing and the gradient are computed on the region plus a margin,
// so the result inside the region equals Canny on the full frame. `gray` is CV_8U single channel.
cv::Mat canny_edges_in_region(const cv::Mat& gray, const cv::Rect& region,
                              const EdgeOptions& options = {});

struct EdgePoint {
  Eigen::Vector2d q_px;          // sub-pixel position (distorted image pixels)
  Eigen::Vector2d gradient_dir;  // unit image gradient (dark → bright)
  double gradient_mag = 0;       // grey levels per pixel (after smoothing)
};

// For every edge pixel of `edges` (CV_8U, non-zero = edge), the sub-pixel maximum of the smoothed
// gradient magnitude along the gradient direction: parabola through |∇I| sampled at −1, 0, +1 px
// along the gradient (bilinear), offset clamped to ±0.5 px. Only pixels inside `region`.
std::vector<EdgePoint> subpixel_edge_points(const cv::Mat& gray, const cv::Mat& edges,
                                            const cv::Rect& region,
                                            const EdgeOptions& options = {});

// Both in one pass: Canny edges of `region` and their sub-pixel points, with the smoothing and
// the Sobel gradients computed once and shared (Canny is given the gradients). The same edges as
// canny_edges_in_region and the same points as subpixel_edge_points on them, at about half the
// cost. Optionally returns the edge map (whole image size, like canny_edges_in_region).
std::vector<EdgePoint> canny_subpixel_edge_points(const cv::Mat& gray, const cv::Rect& region,
                                                  const EdgeOptions& options = {},
                                                  cv::Mat* edges = nullptr);

}  // namespace stereoguide::features
