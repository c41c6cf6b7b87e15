#pragma once
// Stage 3 of the paper's colour path (stairs/stair_detector.hpp): edges of the candidate region on
// a colour-contrast image. The BGR pixel is projected on the chroma of (blob mean − surroundings
// mean), with the grey component removed, so a grey floor's brightness texture vanishes while the
// riser/tread shading (which scales the stair's chroma) stays. **(choice)** The paper runs Canny on
// the image; on these scenes the grey image has little stair/floor contrast. Then Gaussian + Canny
// with sub-pixel points (METHODS A4), undistorted to ideal left pixels (only the points are).
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "stereoguide/camera/brown_camera.hpp"
#include "stereoguide/core/result.hpp"
#include "stereoguide/features/edges.hpp"
#include "stereoguide/stairs/colour_candidate.hpp"

namespace stereoguide::stairs {

// Edge points in ideal left pixels with their unit image gradients (same order and size).
struct EdgeSet {
  std::vector<Eigen::Vector2d> points_ideal_px;
  std::vector<Eigen::Vector2d> gradients;
};

// Mean BGR of the blob's pixels and of the ring around it (the blob dilated by 9×9 minus the
// blob), both inside the candidate region.
struct BlobColours {
  Eigen::Vector3d inside = Eigen::Vector3d::Zero(), ring = Eigen::Vector3d::Zero();
};
BlobColours blob_and_ring_colours(const cv::Mat& left_bgr, const ColourCandidate& candidate);

// The region-sized CV_8U contrast image: stair ↔ surroundings scaled to ≈ 150 grey levels around
// 128 (offset applied before the 8-bit saturation). A `degenerate` failure when blob and ring
// have no chroma difference.
Result<cv::Mat> colour_contrast_image(const cv::Mat& left_bgr, const ColourCandidate& candidate);

// Sub-pixel Canny points of a region-sized image (its crop only: smoothing and gradients replicate
// its border, so the crop's outline makes no edge), moved to image pixels and undistorted to
// ideal pixels of `cam` (points whose undistortion fails are dropped).
EdgeSet region_edge_points(const BrownCamera& cam, const cv::Mat& region_image,
                           const cv::Rect& region, const features::EdgeOptions& options);

}  // namespace stereoguide::stairs
