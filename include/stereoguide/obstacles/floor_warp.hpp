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
// left pixel to the right pixel of the same floor point; −1 also where the left pixel's ray does
// not meet the floor in front of the camera (at and above the horizon). Precondition: rig.ground
// has a value. Any camera pitch, level (pitch 0) included.
//
// grid_step_px = 1 computes every pixel exactly (Newton undistortion per pixel: ~0.5 µs each).
// grid_step_px = s > 1 computes the exact map on a grid of nodes s pixels apart (plus the
// region's last row and column) and fills the pixels between by bilinear interpolation: the map
// is smooth (distortion polynomial ∘ homography), so the interpolation error is about
// s²/8 · max|∂²q_r/∂q_l²| — below 0.05 px for s = 16 on the humanoid head rigs (tested), and
// s² times fewer undistortions.
struct FloorWarpMaps {
  cv::Mat map_u, map_v;
  cv::Rect region;
};
FloorWarpMaps floor_warp_maps(const StereoRig& rig, const cv::Rect& region, int grid_step_px = 1);

// Same maps, but of the region's size only (index (v − region.y, u − region.x)); what the
// segmentation uses, so it never touches pixels outside its region.
// sample_step_px = t > 1: only every t-th left pixel of the region in u and v (map index (y, x) ↔
// left pixel (region.x + t·x, region.y + t·y); map size ⌈w/t⌉ × ⌈h/t⌉), for a reduced-resolution
// segmentation; grid_step_px stays in left pixels.
FloorWarpMaps floor_warp_maps_cropped(const StereoRig& rig, const cv::Rect& region,
                                      int grid_step_px = 1, int sample_step_px = 1);

// Right image (any type) resampled into the left view by the floor homography; pixels whose floor
// point falls outside the right image are 0 and cleared in `valid` (CV_8U, 255 = valid).
cv::Mat warp_right_to_left(const FloorWarpMaps& maps, const cv::Mat& right,
                           cv::Mat* valid = nullptr);

}  // namespace stereoguide::obstacles
