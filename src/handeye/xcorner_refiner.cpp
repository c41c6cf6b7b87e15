#include "stereoguide/handeye/xcorner_refiner.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace stereoguide::handeye {

const char* to_string(XCornerFailure failure) {
  switch (failure) {
    case XCornerFailure::low_contrast:
      return "no checker contrast around the guess";
    case XCornerFailure::moved_too_far:
      return "refinement moved too far from the guess";
    case XCornerFailure::outside_patch:
      return "guess or result outside the patch";
  }
  return "?";
}

XCornerOutcome refine_xcorner(const cv::Mat& patch, const cv::Rect& rect,
                              const Eigen::Vector2d& guess_px, const XCornerRefineOptions& o) {
  XCornerOutcome out;
  cv::Mat grey;
  if (patch.channels() == 3) {
    cv::cvtColor(patch, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = patch;
  }
  const int w = o.window_half_px;
  Eigen::Vector2d local = guess_px - Eigen::Vector2d(rect.x, rect.y);
  if (o.search_radius_px > 0) {
    // Coarse start: the most negative ∂²I/∂u∂v of the smoothed patch near the guess. The mark's
    // light squares are top-right and bottom-left in the image (sim::XCornerMark on a plate
    // facing the camera, plate y up), which makes the saddle's mixed derivative negative and
    // twice that of the squares' outer corners; the corners of a dark plate that the task uses
    // (bottom-left, top-right) have a positive one.
    cv::Mat smooth, dxy;
    grey.convertTo(smooth, CV_32F);
    cv::GaussianBlur(smooth, smooth, cv::Size(0, 0), 1.5);
    cv::Sobel(smooth, dxy, CV_32F, 1, 1, 3);
    double best = 0;
    const double r2 = o.search_radius_px * o.search_radius_px;
    const Eigen::Vector2d centre = local;
    for (int y = w + 1; y < grey.rows - w - 1; ++y) {
      for (int x = w + 1; x < grey.cols - w - 1; ++x) {
        if ((Eigen::Vector2d(x, y) - centre).squaredNorm() > r2) continue;
        const double response = -dxy.at<float>(y, x);
        if (response > best) {
          best = response;
          local = Eigen::Vector2d(x, y);
        }
      }
    }
  }
  const auto inside = [&](const Eigen::Vector2d& q) {
    return q.x() >= w + 1 && q.y() >= w + 1 && q.x() <= grey.cols - w - 2 &&
           q.y() <= grey.rows - w - 2;
  };
  if (!inside(local)) {
    out.failure = XCornerFailure::outside_patch;
    return out;
  }
  // A flat window (no mark in view) has no saddle; cornerSubPix would return the guess.
  const cv::Rect win(static_cast<int>(std::lround(local.x())) - w,
                     static_cast<int>(std::lround(local.y())) - w, 2 * w + 1, 2 * w + 1);
  double lo = 0, hi = 0;
  cv::minMaxLoc(grey(win), &lo, &hi);
  if (hi - lo < o.min_contrast_grey) {
    out.failure = XCornerFailure::low_contrast;
    return out;
  }
  std::vector<cv::Point2f> q{
      cv::Point2f(static_cast<float>(local.x()), static_cast<float>(local.y()))};
  cv::cornerSubPix(grey, q, cv::Size(w, w), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                    o.max_iterations, o.epsilon_px));
  const Eigen::Vector2d refined(q[0].x, q[0].y);
  if (!refined.allFinite() || !inside(refined)) {
    out.failure = XCornerFailure::outside_patch;
    return out;
  }
  if ((refined - local).norm() > o.max_shift_px) {
    out.failure = XCornerFailure::moved_too_far;
    return out;
  }
  out.value = XCornerEstimate{refined + Eigen::Vector2d(rect.x, rect.y)};
  return out;
}

}  // namespace stereoguide::handeye
