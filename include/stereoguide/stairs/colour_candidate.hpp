#pragma once
// Stage 1 of the paper's colour path (stairs/stair_detector.hpp): the stair-coloured region of the
// left image (METHODS A5: "the stair is known by colour"). The largest blob of the HSV mask is
// found on a 4× subsampled image (1/16 of the colour conversions), then the mask, a 3×3 opening
// and the blob are recomputed at full resolution only around it.
#include <opencv2/core.hpp>

#include "stereoguide/core/result.hpp"
#include "stereoguide/stairs/colour_blob.hpp"
#include "stereoguide/stairs/stair_options.hpp"

namespace stereoguide::stairs {

// The candidate region is the blob's box grown by this many pixels on every side (clipped).
inline constexpr int kCandidateMarginPx = 8;

struct ColourCandidate {
  cv::Rect search;    // full-resolution rectangle the blob was found in (image pixels)
  Blob blob;          // its pixels, in `search` coordinates
  cv::Rect blob_px;   // the blob's box, image pixels
  cv::Rect region;    // blob box + kCandidateMarginPx, clipped: what the later stages look at
  cv::Mat blob_mask;  // CV_8U, region-sized: 255 on the blob's pixels
};

// HSV mask (255 inside) of a BGR image: OpenCV ranges (H 0–180, S and V 0–255); a low H above the
// high one is a hue range through 0, [low, 180) ∪ [0, high].
cv::Mat colour_mask(const cv::Mat& bgr, const cv::Scalar& hsv_low, const cv::Scalar& hsv_high);

// The largest blob of options.hsv_low … hsv_high with at least options.min_blob_area_px pixels;
// a not_found failure ("no region of the stair colour") otherwise. left_bgr: CV_8UC3.
Result<ColourCandidate> find_colour_candidate(const cv::Mat& left_bgr, const StairOptions& options);

}  // namespace stereoguide::stairs
