#pragma once
// The reported stair measurement (DESIGN.md `stairs` keys): the inverse-variance weighted mean of
// the floor-constraint and triangulated estimates (the floor constraint alone when triangulation
// failed), with its 1σ. End points: those of the floor constraint (the more precise method).
#include <optional>

#include "stereoguide/stairs/stair_estimate.hpp"

namespace stereoguide::stairs {

MethodEstimate combine_estimates(const MethodEstimate& floor_constraint,
                                 const std::optional<MethodEstimate>& triangulated);

}  // namespace stereoguide::stairs
