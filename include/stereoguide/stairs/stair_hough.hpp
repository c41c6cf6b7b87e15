#pragma once
// Stage 4 of the stair stages (stairs/stair_detector.hpp): the standard Hough transform with the
// enhanced peak detector or plain NMS (METHODS A4, features/hough.hpp) over a region's edge points.
// Votes are cast in coordinates centred on the points' bounding box, so the accumulator spans only
// the region's half-diagonal in ρ (not the image's), and the lines are moved back:
// n·(q − c) = ρ ⇔ n·q = ρ + n·c.
#include <vector>

#include "stereoguide/features/hough.hpp"
#include "stereoguide/stairs/contrast_edges.hpp"
#include "stereoguide/stairs/stair_options.hpp"

namespace stereoguide::stairs {

// Lines in ideal left pixels, strongest first. Uses options.hough, .hough_gradient_window_deg and
// .peak_detector. Precondition: edges not empty.
std::vector<features::HoughLine> hough_stair_lines(const EdgeSet& edges,
                                                   const StairOptions& options);

}  // namespace stereoguide::stairs
