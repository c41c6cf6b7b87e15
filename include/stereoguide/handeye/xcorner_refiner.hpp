#pragma once
// Sub-pixel position of a printed checker X-corner (2 × 2 squares, sim::XCornerMark) in an image
// patch: the point where the four squares meet, a saddle of the image intensity.
//
// Method: cv::cornerSubPix (OpenCV's chessboard-corner refinement) on the grey patch, window
// (2·window_half_px + 1)², from the guess. It solves Σ g gᵀ (q − p) = 0 over the window, i.e. the
// point q that every gradient g at p is orthogonal to q − p — which holds for *any* straight edges
// through q, whatever their angles, so perspective and plate yaw do not bias it; a saddle-point
// (quadratic) fit is unbiased only while the blurred pattern is point-symmetric inside its window,
// and needs a smoothing window larger than this one. The window must stay inside the 2 × 2
// pattern (half-size below one square in pixels): beyond it the squares' outer edges do not pass
// through q and would pull the estimate. cornerSubPix converges from about a window away; with
// search_radius_px > 0 the start is first moved to the strongest
// saddle response (most negative mixed second derivative of the smoothed patch: the mark's light
// squares are top-right and bottom-left in the image) within that radius.
// Pixels: docs/conventions.md.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

namespace stereoguide::handeye {

struct XCornerRefineOptions {
  int window_half_px = 4;     // < one square in pixels at the shortest focal length
  double max_shift_px = 6.0;  // a result farther from the start than this is a failure
  // > 0: coarse saddle search around the guess first. The squares' outer corners are also fixed
  // points of cornerSubPix, one square away: from a guess a few pixels off (an unpredicted move)
  // it converged to them (measured: tracking rms 2.2 px over servo runs without the search).
  double search_radius_px = 6.0;
  double min_contrast_grey = 40.0;  // light − dark inside the window (grey levels)
  int max_iterations = 40;
  double epsilon_px = 1e-3;
};

enum class XCornerFailure { low_contrast, moved_too_far, outside_patch };

struct XCornerEstimate {
  Eigen::Vector2d q_px = Eigen::Vector2d::Zero();  // full-image pixels
};

struct XCornerOutcome {
  std::optional<XCornerEstimate> value;
  std::optional<XCornerFailure> failure;
  explicit operator bool() const { return value.has_value(); }
};

// `patch` (CV_8UC3 BGR or CV_8UC1) covers `rect` of the full image; `guess_px` full-image pixels.
XCornerOutcome refine_xcorner(const cv::Mat& patch, const cv::Rect& rect,
                              const Eigen::Vector2d& guess_px,
                              const XCornerRefineOptions& options = {});

const char* to_string(XCornerFailure failure);

}  // namespace stereoguide::handeye
