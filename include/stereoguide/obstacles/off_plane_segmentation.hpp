#pragma once
// Off-floor structure from the ground-plane constraint (METHODS A3, paper A §III.C): the right
// image warped onto the left by the floor homography coincides with the left image on the floor;
// elsewhere it is displaced. The difference |I_left − I_right2left| after photometric
// normalisation (per-channel gain and offset of the right image fitted robustly to the left over
// the valid area) is smoothed, thresholded at a multiple of its median (the noise level), cleaned
// by morphology and split into connected regions. Each region's floor footprint: its lowest pixel
// in every column is taken as where it stands on the floor and intersected with the ground plane.
// Limits (measured, session 4): the parallax against the floor warp runs along the epipolar lines
// (the image rows of a side-by-side rig), so uniform paint shows only its non-horizontal outline
// (a solid box: its vertical edges), and it grows from 0 at the foot, so a region's lowest pixel is
// some centimetres up and its footprint lies beyond the foot: +8–13 cm for a 0.3 m box at 1.8 m,
// +18 cm for a tall one at 2.4 m (camera 1.6 m up, f 600 px, 9 cm baseline).
// Pixels: docs/conventions.md; metres, left camera frame.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::obstacles {

struct OffPlaneOptions {
  double smoothing_px = 2.0;      // Gaussian σ of the difference image
  double threshold_factor = 4.0;  // threshold = max(min_threshold, factor · median difference)
  double min_threshold = 12.0;    // grey levels (sum over channels / 3)
  int close_px = 7;               // morphological closing kernel
  int min_area_px = 150;
  cv::Rect region;  // empty = whole image
  // The floor warp is exact on a grid of nodes this far apart and bilinear between
  // (obstacles/floor_warp.hpp; 1 = every pixel exact). Segmentation needs ~0.1 px, not 1e-3.
  int warp_grid_px = 16;
  // true: the result images have the left image's size (zero outside the region); false: the
  // region's size only (OffPlaneResult::region says where), for callers that look at one region.
  bool full_size_outputs = true;
  // false: only the mask (and images) are computed, no connected regions or footprints (for a
  // caller that only asks whether a known region stands off the floor).
  bool find_regions = true;
  // t > 1: segment only every t-th pixel of the region in u and v (result images ⌈w/t⌉ × ⌈h/t⌉,
  // index (y, x) ↔ left pixel (region.x + t·x, region.y + t·y)); smoothing and closing are
  // scaled by 1/t, the 3×3 opening is left out (it would erase t-times wider structures). About
  // t² times less work, for a caller that only asks whether a region stands off the floor.
  // Requires full_size_outputs = false and find_regions = false.
  int subsample = 1;
};

struct OffPlaneRegion {
  cv::Rect bbox_px;
  int area_px = 0;
  std::vector<Eigen::Vector3d>
      footprint_left_m;  // floor points under the region, by column (left → right)
  Eigen::Vector3d nearest_left_m =
      Eigen::Vector3d::Zero();    // footprint point nearest the camera foot
  double nearest_distance_m = 0;  // along the floor from the point under the left camera
  // The region reaches the edge of what was measured — the image or crop border, the band the
  // right camera does not see, the horizon (within the warp's invalid margin): the object goes on
  // out of view, so its footprint is incomplete — at the bottom border its foot is out of view
  // and may be nearer than nearest_distance_m.
  bool cut_by_image_border = false;
};

struct OffPlaneResult {
  cv::Mat right_to_left;  // warped right image (BGR) in the left view
  cv::Mat difference;     // CV_32F normalised difference (grey levels)
  cv::Mat mask;           // CV_8U off-plane mask (255)
  cv::Mat valid;          // CV_8U, 255 where the warp is defined
  double threshold = 0;
  std::vector<OffPlaneRegion> regions;  // largest first (boxes and footprints in full-image pixels)
  cv::Rect region;                      // the region processed (clipped to the image)
};

// segment_off_plane()'s precondition on input from outside the program (a Python caller):
// throws Error naming `where` (and the argument or option) unless the rig has a ground plane,
// both images are BGR CV_8UC3 of the rig's size, min_area_px >= 1 and the thresholds are >= 0.
void check_off_plane_input(const StereoRig& rig, const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                           const OffPlaneOptions& options, const std::string& where);

// Precondition: rig.ground has a value; images BGR CV_8UC3 of the rig's size.
OffPlaneResult segment_off_plane(const StereoRig& rig, const cv::Mat& left_bgr,
                                 const cv::Mat& right_bgr, const OffPlaneOptions& options = {});

// Draws the regions and footprint distances onto a copy of the left image.
cv::Mat draw_off_plane_overlay(const cv::Mat& left_bgr, const OffPlaneResult& result);

}  // namespace stereoguide::obstacles
