#include "stereoguide/stairs/off_plane_check.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "stereoguide/obstacles/off_plane_segmentation.hpp"

namespace stereoguide::stairs {

Result<double> check_off_plane(const StereoRig& rig, const cv::Mat& left_bgr,
                               const cv::Mat& right_bgr, const ColourCandidate& candidate,
                               const StairOptions& options) {
  obstacles::OffPlaneOptions oo;
  oo.region = candidate.region;
  oo.min_area_px = 1;
  oo.full_size_outputs = false;
  oo.find_regions = false;
  constexpr int kSub = 2;
  oo.subsample = kSub;
  const auto off = obstacles::segment_off_plane(rig, left_bgr, right_bgr, oo);
  cv::Mat blob_sub(off.mask.size(), CV_8U);
  for (int y = 0; y < blob_sub.rows; ++y) {
    const unsigned char* src = candidate.blob_mask.ptr<unsigned char>(kSub * y);
    unsigned char* dst = blob_sub.ptr<unsigned char>(y);
    for (int x = 0; x < blob_sub.cols; ++x) dst[x] = src[kSub * x];
  }
  cv::Mat near_blob;
  const int m_sub = kCandidateMarginPx / kSub;
  cv::dilate(blob_sub, near_blob,
             cv::getStructuringElement(cv::MORPH_RECT, {2 * m_sub + 1, 2 * m_sub + 1}));
  const double frac = static_cast<double>(cv::countNonZero(off.mask & near_blob)) /
                      std::max(1, cv::countNonZero(blob_sub));
  if (frac >= options.min_off_plane_fraction) return frac;
  // A side-by-side rig's parallax runs along the image rows, so a band of uniform colour across
  // the whole image (a wide stair whose ends are out of view) shows none: a riser and a stripe
  // painted on the floor look alike there. Say so rather than call it flat.
  const cv::Rect& blob = candidate.blob_px;
  if (blob.x <= 1 && blob.br().x >= left_bgr.cols - 1)
    return Failure{FailureKind::rejected,
                   "the colour region spans the image width, so its ends, where a stair stands out "
                   "of the floor plane, are out of view (--no-off-plane-check measures it as a "
                   "stair anyway)"};
  // Most of it outside the right camera's view (a near stair seen with a wide baseline): its
  // outline there cannot show parallax either.
  if (2 * cv::countNonZero(off.valid & blob_sub) < cv::countNonZero(blob_sub))
    return Failure{FailureKind::rejected,
                   "most of the colour region is out of the right camera's view, so the "
                   "floor-plane check cannot see it stand off the floor (--no-off-plane-check "
                   "measures it as a stair anyway)"};
  return Failure{FailureKind::rejected, "the colour region lies on the floor plane"};
}

}  // namespace stereoguide::stairs
