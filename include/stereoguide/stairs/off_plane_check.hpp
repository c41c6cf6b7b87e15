#pragma once
// Stage 2 of the paper's colour path (stairs/stair_detector.hpp): the colour region must stand off
// the floor plane (METHODS A3): a flat patch of the colour painted on the floor is no stair.
// Uniform paint shows parallax against the floor warp only where its outline is displaced, so the
// off-plane pixels are counted in the blob dilated by the candidate margin, relative to the blob's
// area, at half resolution (the question is only whether the outline is displaced, which a quarter
// of the pixels answers as well, at a quarter of the cost).
#include <opencv2/core.hpp>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/result.hpp"
#include "stereoguide/stairs/colour_candidate.hpp"
#include "stereoguide/stairs/stair_options.hpp"

namespace stereoguide::stairs {

// The fraction of off-plane pixels near the blob (≥ options.min_off_plane_fraction), or a
// `rejected` failure that says why: the region lies on the floor plane, or the check cannot see
// it stand off the floor (it spans the image width; most of it is out of the right camera's
// view). Precondition: rig.ground; images CV_8UC3 of the rig's size.
Result<double> check_off_plane(const StereoRig& rig, const cv::Mat& left_bgr,
                               const cv::Mat& right_bgr, const ColourCandidate& candidate,
                               const StairOptions& options);

}  // namespace stereoguide::stairs
