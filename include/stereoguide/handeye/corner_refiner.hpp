#pragma once
// Sub-pixel corner of a plate (paper B's floppy disks, rounded corners) in an image patch: the two
// edges that meet at the corner are fitted as straight lines away from the rounded tip and
// intersected, so the result is the virtual sharp corner (the plate's geometric corner), not the
// rounded tip — what paper B extrapolates to as well (§4.1).
//
// Method: Sobel gradient; edge points by non-maximum suppression along the gradient with a
// parabolic sub-pixel peak; points within [exclusion_radius_px, fit_radius_px] of the current
// corner estimate; split into the two edges by 2-means on the doubled gradient angle (edges are
// orientations mod π); magnitude-weighted total-least-squares line per edge with one residual
// rejection pass; intersection. Iterated from the initial guess. Pixels: docs/conventions.md.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

namespace stereoguide::handeye {

struct CornerRefineOptions {
  double exclusion_radius_px = 4.0;  // skip the rounded tip (and blur) around the corner
  double fit_radius_px = 13.0;       // use edge points up to this distance
  double min_gradient = 6.0;         // grey levels per pixel (Sobel/8), absolute floor
  double relative_threshold = 0.3;   // of the strongest gradient in the patch
  int min_points_per_edge = 4;
  double min_edge_angle_rad = 0.35;  // the two edges must differ by ≥ 20°
  int iterations = 3;
};

enum class CornerFailure { no_edges, one_edge_only, parallel_edges, moved_too_far };

struct CornerEstimate {
  Eigen::Vector2d q_px = Eigen::Vector2d::Zero();  // full-image pixels
  double sigma_px = 0;                             // 1σ from the line fits' residuals (formal)
  int points = 0;
  Eigen::Vector2d edge_dir_a = Eigen::Vector2d::Zero(),
                  edge_dir_b = Eigen::Vector2d::Zero();  // unit directions of the two fitted edges
};

struct CornerOutcome {
  std::optional<CornerEstimate> value;
  std::optional<CornerFailure> failure;
  explicit operator bool() const { return value.has_value(); }
};

// `patch` (CV_8UC3 BGR or CV_8UC1) covers `rect` of the full image; `guess_px` full-image pixels.
CornerOutcome refine_corner(const cv::Mat& patch, const cv::Rect& rect,
                            const Eigen::Vector2d& guess_px,
                            const CornerRefineOptions& options = {});

const char* to_string(CornerFailure failure);

}  // namespace stereoguide::handeye
