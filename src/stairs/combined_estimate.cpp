#include "stereoguide/stairs/combined_estimate.hpp"

#include <algorithm>
#include <cmath>

namespace stereoguide::stairs {

namespace {

// Inverse-variance mean of a (1σ sa) and b (1σ sb); s receives its 1σ.
double fuse(double a, double sa, double b, double sb, double& s) {
  const double wa = 1.0 / std::max(sa * sa, 1e-18), wb = 1.0 / std::max(sb * sb, 1e-18);
  s = std::sqrt(1.0 / (wa + wb));
  return (wa * a + wb * b) / (wa + wb);
}

}  // namespace

MethodEstimate combine_estimates(const MethodEstimate& floor_constraint,
                                 const std::optional<MethodEstimate>& triangulated) {
  MethodEstimate out = floor_constraint;
  if (!triangulated) return out;
  const StairEstimate& fc = floor_constraint.estimate;
  const StairEstimate& te = triangulated->estimate;
  const StairUncertainty& sf = floor_constraint.sigma;
  const StairUncertainty& st = triangulated->sigma;
  out.estimate.distance_m =
      fuse(fc.distance_m, sf.distance_m, te.distance_m, st.distance_m, out.sigma.distance_m);
  out.estimate.yaw_deg = fuse(fc.yaw_deg, sf.yaw_deg, te.yaw_deg, st.yaw_deg, out.sigma.yaw_deg);
  if (fc.step_height_m && te.step_height_m && sf.step_height_m && st.step_height_m) {
    double s = 0;
    out.estimate.step_height_m =
        fuse(*fc.step_height_m, *sf.step_height_m, *te.step_height_m, *st.step_height_m, s);
    out.sigma.step_height_m = s;
  }
  return out;
}

}  // namespace stereoguide::stairs
