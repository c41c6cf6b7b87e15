#include "stereoguide/ball/crude_baseline.hpp"

#include <opencv2/imgproc.hpp>

#include "stereoguide/geometry/triangulation.hpp"

namespace stereoguide::ball {

std::optional<Eigen::Vector2d> largest_blob_centroid(const cv::Mat& bgr, const HsvRange& range) {
  const ColorModel model(range);
  const cv::Mat mask = model.mask(bgr, cv::Rect(0, 0, bgr.cols, bgr.rows));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const std::vector<cv::Point>* best = nullptr;
  double best_area = 0;
  for (const auto& c : contours) {
    const double a = cv::contourArea(c);
    if (a > best_area) {
      best_area = a;
      best = &c;
    }
  }
  if (!best) return std::nullopt;
  const cv::Moments m = cv::moments(*best);
  if (!(m.m00 > 0)) return std::nullopt;
  return Eigen::Vector2d(m.m10 / m.m00, m.m01 / m.m00);
}

std::optional<CrudeBallEstimate> crude_ball_baseline(const StereoRig& rig, const cv::Mat& left_bgr,
                                                     const cv::Mat& right_bgr,
                                                     const HsvRange& range) {
  const auto ql = largest_blob_centroid(left_bgr, range);
  const auto qr = largest_blob_centroid(right_bgr, range);
  if (!ql || !qr) return std::nullopt;
  const auto p = triangulate_linear(rig, *ql, *qr);
  if (!p) return std::nullopt;
  return CrudeBallEstimate{*ql, *qr, p->p_left};
}

}  // namespace stereoguide::ball
