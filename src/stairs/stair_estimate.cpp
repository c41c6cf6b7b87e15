#include "stereoguide/stairs/stair_estimate.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace stereoguide::stairs {

features::RefinedLine shifted_line(features::RefinedLine line, double d_offset_px,
                                   double d_angle_rad) {
  line.centroid += d_offset_px * line.normal;
  const Eigen::Rotation2Dd rot(d_angle_rad);
  line.normal = rot * line.normal;
  line.direction = rot * line.direction;
  line.offset_px = line.normal.dot(line.centroid);
  return line;
}

std::vector<features::RefinedLine> perturbed_riser_tops(const features::RefinedLine& riser_top,
                                                        const StairOptions& options) {
  return {shifted_line(riser_top,
                       std::hypot(riser_top.sigma_offset_px, options.riser_top_systematic_px), 0),
          shifted_line(riser_top, 0, riser_top.sigma_angle_rad)};
}

}  // namespace stereoguide::stairs
