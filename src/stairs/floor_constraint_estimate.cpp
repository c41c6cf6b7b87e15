#include "stereoguide/stairs/floor_constraint_estimate.hpp"

#include <cmath>
#include <vector>

#include "stereoguide/stairs/stair_geometry.hpp"

namespace stereoguide::stairs {

namespace {

// 1σ of distance, yaw and step height of the floor-constraint estimate `fc` (its floor line `fm`).
StairUncertainty floor_constraint_sigma(const StereoRig& rig, const features::RefinedLine& B,
                                        const std::optional<features::RefinedLine>& top,
                                        const StairEstimate& fc, const FloorLineMeasure& fm,
                                        const StairOptions& options) {
  struct Shifted {
    FloorLineMeasure floor;
    std::optional<double> height_m;
  };
  std::vector<Shifted> perturbed;  // a perturbation whose rays miss the floor adds nothing
  auto measure = [&](const features::RefinedLine& base_line,
                     const std::optional<features::RefinedLine>& riser_top) {
    const auto pa = floor_point_of_ideal_px(rig, base_line.point_at(B.t_min));
    const auto pb = floor_point_of_ideal_px(rig, base_line.point_at(B.t_max));
    if (pa && pb)
      perturbed.push_back({measure_floor_line(*rig.ground, *pa, *pb),
                           riser_top ? height_on_riser(rig, *pa, *pb, *riser_top) : std::nullopt});
  };
  measure(shifted_line(B, B.sigma_offset_px, 0), top);
  measure(shifted_line(B, 0, B.sigma_angle_rad), top);
  if (top)
    for (const auto& T : perturbed_riser_tops(*top, options)) measure(B, T);
  double vd = 0, vy = 0, vh = 0;
  for (const auto& m : perturbed) {
    vd += std::pow(m.floor.distance_m - fm.distance_m, 2);
    vy += std::pow(m.floor.yaw_deg - fm.yaw_deg, 2);
    if (fc.step_height_m && m.height_m) vh += std::pow(*m.height_m - *fc.step_height_m, 2);
  }
  StairUncertainty s;
  s.distance_m = std::sqrt(vd);
  s.yaw_deg = std::sqrt(vy);
  if (fc.step_height_m) s.step_height_m = std::sqrt(vh);
  return s;
}

}  // namespace

Result<MethodEstimate> estimate_floor_constraint(
    const StereoRig& rig, const features::RefinedLine& baseline,
    const std::optional<features::RefinedLine>& riser_top, const StairOptions& options) {
  MethodEstimate out;
  StairEstimate& fc = out.estimate;
  const std::array<Eigen::Vector2d, 2> ends_ideal{baseline.start(), baseline.end()};
  for (int e = 0; e < 2; ++e) {
    const auto p = floor_point_of_ideal_px(rig, ends_ideal[e]);
    if (!p)
      return Failure{FailureKind::out_of_view,
                     "the baseline does not meet the floor in front of the camera"};
    fc.endpoints_left_m[e] = *p;
  }
  const auto fm = measure_floor_line(*rig.ground, fc.endpoints_left_m[0], fc.endpoints_left_m[1]);
  fc.distance_m = fm.distance_m;
  fc.yaw_deg = fm.yaw_deg;
  if (riser_top)
    fc.step_height_m =
        height_on_riser(rig, fc.endpoints_left_m[0], fc.endpoints_left_m[1], *riser_top);
  out.sigma = floor_constraint_sigma(rig, baseline, riser_top, fc, fm, options);
  return out;
}

}  // namespace stereoguide::stairs
