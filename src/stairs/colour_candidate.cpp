#include "stereoguide/stairs/colour_candidate.hpp"

#include <opencv2/imgproc.hpp>

namespace stereoguide::stairs {

cv::Mat colour_mask(const cv::Mat& bgr, const cv::Scalar& hsv_low, const cv::Scalar& hsv_high) {
  cv::Mat hsv, m;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  if (hsv_low[0] <= hsv_high[0]) {
    cv::inRange(hsv, hsv_low, hsv_high, m);
  } else {  // hue range through 0 (red): [low, 180) ∪ [0, high]
    cv::Mat m2;
    cv::inRange(hsv, hsv_low, cv::Scalar(180, hsv_high[1], hsv_high[2]), m);
    cv::inRange(hsv, cv::Scalar(0, hsv_low[1], hsv_low[2]), hsv_high, m2);
    m |= m2;
  }
  return m;
}

Result<ColourCandidate> find_colour_candidate(const cv::Mat& left_bgr,
                                              const StairOptions& options) {
  constexpr int kCoarse = 4;
  const Failure none{FailureKind::not_found, "no region of the stair colour"};
  const cv::Rect image_rect(0, 0, left_bgr.cols, left_bgr.rows);
  ColourCandidate c;
  {
    // Every kCoarse-th pixel (what INTER_NEAREST resizing picks, without its set-up cost).
    cv::Mat small(left_bgr.rows / kCoarse, left_bgr.cols / kCoarse, CV_8UC3);
    for (int y = 0; y < small.rows; ++y) {
      const cv::Vec3b* src = left_bgr.ptr<cv::Vec3b>(kCoarse * y);
      cv::Vec3b* dst = small.ptr<cv::Vec3b>(y);
      for (int x = 0; x < small.cols; ++x) dst[x] = src[kCoarse * x];
    }
    // Blob choice: exactly the largest component of connectedComponentsWithStats, from row runs
    // (stairs/colour_blob.hpp).
    const auto coarse = largest_blob(colour_mask(small, options.hsv_low, options.hsv_high));
    if (!coarse || kCoarse * kCoarse * coarse->area_px < options.min_blob_area_px) return none;
    // Full-resolution pixels between the subsampled ones, and the opening.
    const int pad = 2 * kCoarse;
    c.search =
        cv::Rect(kCoarse * coarse->bbox.x - pad, kCoarse * coarse->bbox.y - pad,
                 kCoarse * coarse->bbox.width + 2 * pad, kCoarse * coarse->bbox.height + 2 * pad) &
        image_rect;
  }
  cv::Mat mask = colour_mask(left_bgr(c.search), options.hsv_low, options.hsv_high);
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  auto fine = largest_blob(mask);
  if (!fine || fine->area_px < options.min_blob_area_px) return none;
  c.blob = std::move(*fine);
  c.blob_px = c.blob.bbox + c.search.tl();
  const int margin = kCandidateMarginPx;
  c.region = cv::Rect(c.blob_px.x - margin, c.blob_px.y - margin, c.blob_px.width + 2 * margin,
                      c.blob_px.height + 2 * margin) &
             image_rect;
  // The blob's mask over the candidate region (the blob lies inside `search`).
  c.blob_mask = cv::Mat::zeros(c.region.size(), CV_8U);
  paint_blob(c.blob, c.blob_mask, c.search.tl() - c.region.tl());
  return c;
}

}  // namespace stereoguide::stairs
