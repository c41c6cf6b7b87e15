#pragma once
// The triangulated estimate (METHODS A5, paper A Fig. 12's "stereo"): the baseline's end points
// matched in the right image by ROI SAD block matching along the epipolar curve (no dense
// disparity; features/sad_matcher.hpp), restricted to depths [0.6, 1.6] × the floor constraint's,
// triangulated (geometry/triangulation.hpp); distance, yaw and step height the same way as the
// floor constraint's, from the triangulated end points. 1σ: each right match moved by
// StairOptions::matching_sigma_px along u, plus the riser top's terms, in quadrature.
#include <array>
#include <optional>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/result.hpp"
#include "stereoguide/features/line_fit.hpp"
#include "stereoguide/geometry/triangulation.hpp"
#include "stereoguide/stairs/stair_estimate.hpp"
#include "stereoguide/stairs/stair_options.hpp"

namespace stereoguide::stairs {

struct EndpointMatch {
  Eigen::Vector2d q_right_px;  // distorted right pixels
  StereoPoint point;
};
using EndpointMatches = std::array<std::optional<EndpointMatch>, 2>;

// Matches of the baseline's end points (distorted left pixels), each searched around its expected
// depth (left-frame z, from the floor constraint). An end whose match fails, is ambiguous, lies at
// the search limit or does not triangulate has none. Grey values are converted only in the blocks
// the SAD reads. Images BGR CV_8UC3 of the rig's size.
EndpointMatches match_baseline_ends(const StereoRig& rig, const cv::Mat& left_bgr,
                                    const cv::Mat& right_bgr,
                                    const std::array<Eigen::Vector2d, 2>& ends_px,
                                    const std::array<double, 2>& expected_depth_m,
                                    const StairOptions& options);

// A `rejected` failure when both ends matched but triangulate well off the floor, beyond what a
// matching error explains (more than max(max_baseline_height_m, 5σ) with σ the height change of a
// match off by matching_sigma_px): the edge is not where a stair meets the floor — something
// standing on the floor with an edge above, seen from a rig whose ground plane is wrong, or no
// stair. nullopt otherwise. Not meant for a partial view (an end at the image border is no corner,
// and a match along a straight edge there can put it anywhere).
std::optional<Failure<>> baseline_off_floor(const StereoRig& rig, const EndpointMatches& matches,
                                            const std::array<Eigen::Vector2d, 2>& ends_px,
                                            const StairOptions& options);

// The estimate when both ends matched within max_baseline_height_m of the floor; nullopt
// otherwise. riser_top in ideal left pixels. Precondition: rig.ground.
std::optional<MethodEstimate> estimate_triangulated(
    const StereoRig& rig, const EndpointMatches& matches,
    const std::array<Eigen::Vector2d, 2>& ends_px,
    const std::optional<features::RefinedLine>& riser_top, const StairOptions& options);

}  // namespace stereoguide::stairs
