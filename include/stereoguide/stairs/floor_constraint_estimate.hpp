#pragma once
// The floor-constraint estimate (METHODS A3/A5, paper A Fig. 12's "ground constraint"): the rays of
// the refined baseline's end points meet the ground plane; distance and yaw of the floor line
// through them (stairs/stair_geometry.hpp, measure_floor_line); the step height is the riser top
// (the next parallel line above the baseline) cut with the vertical riser plane through the
// baseline. 1σ by first-order propagation of the line fits (numerical): the baseline moved by its
// σ of offset, then of angle; the riser top by its σ of offset (with the systematic part,
// StairOptions::riser_top_systematic_px) and of angle; the effects added in quadrature. The step
// height depends on both lines: the baseline places the riser plane, the top line cuts it.
#include <optional>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/result.hpp"
#include "stereoguide/features/line_fit.hpp"
#include "stereoguide/stairs/stair_estimate.hpp"
#include "stereoguide/stairs/stair_options.hpp"

namespace stereoguide::stairs {

// Baseline and riser top in ideal left pixels; end points ordered as the baseline's direction.
// An `out_of_view` failure when a baseline end's ray does not meet the floor in front of the
// camera. Precondition: rig.ground.
Result<MethodEstimate> estimate_floor_constraint(
    const StereoRig& rig, const features::RefinedLine& baseline,
    const std::optional<features::RefinedLine>& riser_top, const StairOptions& options);

}  // namespace stereoguide::stairs
