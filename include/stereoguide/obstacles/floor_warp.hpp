#pragma once
// The ground-plane constraint as an image operation (METHODS A3, paper A §III.C): the right image
// warped onto the left through the floor homography, "I_right2left". Floor points coincide with
// the left image; anything off the floor is displaced. Distortion is handled exactly: a left pixel
// is undistorted, mapped by H_lr = H_rl⁻¹ (ideal pixels), distorted by the right camera and sampled
// there (one remap, no undistorted intermediate image). Pixels: docs/conventions.md.
#include <opencv2/core.hpp>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::obstacles {

// remap() maps (CV_32FC1 each, left image size, inside `region` only; −1 elsewhere) taking each
// left pixel to the right pixel of the same floor point. Precondition: rig.ground has a value.
struct FloorWarpMaps {
  cv::Mat map_u, map_v;
  cv::Rect region;
};
FloorWarpMaps floor_warp_maps(const StereoRig& rig, const cv::Rect& region);

// Right image (any type) resampled into the left view by the floor homography; pixels whose floor
// point falls outside the right image are 0 and cleared in `valid` (CV_8U, 255 = valid).
cv::Mat warp_right_to_left(const FloorWarpMaps& maps, const cv::Mat& right, cv::Mat* valid = nullptr);

}  // namespace stereoguide::obstacles
