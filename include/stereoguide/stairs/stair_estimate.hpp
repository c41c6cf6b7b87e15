#pragma once
// What one measurement method gives for a stair (METHODS A5; paper A Fig. 12 compares them): the
// baseline's end points, distance, yaw and step height, and their 1σ. Frames: docs/conventions.md.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "stereoguide/features/line_fit.hpp"
#include "stereoguide/stairs/stair_options.hpp"

namespace stereoguide::stairs {

struct StairEstimate {
  std::array<Eigen::Vector3d, 2> endpoints_left_m{Eigen::Vector3d::Zero(),
                                                  Eigen::Vector3d::Zero()};  // by left-image u
  double distance_m = 0;
  double yaw_deg = 0;
  std::optional<double> step_height_m;
};

struct StairUncertainty {  // 1σ
  double distance_m = 0;
  double yaw_deg = 0;
  std::optional<double> step_height_m;
};

// An estimate with its 1σ.
struct MethodEstimate {
  StairEstimate estimate;
  StairUncertainty sigma;
};

// First-order propagation of the line fits (features::RefinedLine's σ of offset and angle) is
// numerical: each estimate is recomputed with one line moved by one 1σ at a time.

// The line moved by d_offset_px along its normal and turned by d_angle_rad about its centroid.
features::RefinedLine shifted_line(features::RefinedLine line, double d_offset_px,
                                   double d_angle_rad);

// The riser top moved by its 1σ in offset (fit plus options.riser_top_systematic_px in
// quadrature), then by its 1σ in angle.
std::vector<features::RefinedLine> perturbed_riser_tops(const features::RefinedLine& riser_top,
                                                        const StairOptions& options);

}  // namespace stereoguide::stairs
