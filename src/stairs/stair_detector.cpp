#include "stereoguide/stairs/stair_detector.hpp"

#include <chrono>
#include <cmath>

#include "stereoguide/core/error.hpp"
#include "stereoguide/stairs/baseline_choice.hpp"
#include "stereoguide/stairs/colour_candidate.hpp"
#include "stereoguide/stairs/combined_estimate.hpp"
#include "stereoguide/stairs/contrast_edges.hpp"
#include "stereoguide/stairs/floor_constraint_estimate.hpp"
#include "stereoguide/stairs/off_plane_check.hpp"
#include "stereoguide/stairs/stair_hough.hpp"
#include "stereoguide/stairs/stereo_consistency.hpp"
#include "stereoguide/stairs/triangulated_estimate.hpp"

namespace stereoguide::stairs {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Malformed input throws (a rig without a ground plane, images that are not the rig's).
void check_inputs(const StereoRig& rig, const cv::Mat& left_bgr, const cv::Mat& right_bgr) {
  if (!rig.ground)
    throw Error(
        "the rig has no ground_plane; measure one with `stereoguide ground --rig RIG --left L "
        "--right R (--board 9x6 --square S | --height H --pitch-deg P) -o RIG`",
        "rig:ground_plane");
  if (left_bgr.size() != rig.image_size() || right_bgr.size() != rig.image_size())
    throw Error("image size " + std::to_string(left_bgr.cols) + "x" +
                    std::to_string(left_bgr.rows) + " / " + std::to_string(right_bgr.cols) + "x" +
                    std::to_string(right_bgr.rows) + " differs from the rig's " +
                    std::to_string(rig.left.width) + "x" + std::to_string(rig.left.height),
                "images");
  if (left_bgr.type() != CV_8UC3 || right_bgr.type() != CV_8UC3)
    throw Error("images must be 8-bit BGR", "images");
  // Yaw is measured from the camera's forward direction on the floor (DESIGN.md `stairs`), which
  // a camera looking straight down does not have (T_left_floor's precondition; it aborted).
  const Eigen::Vector3d& n_floor = rig.ground->normal_left;
  if ((Eigen::Vector3d::UnitZ() - n_floor * n_floor.z()).norm() <= 1e-9)
    throw Error(
        "the left camera looks straight down at the floor (optical axis along the ground plane's "
        "normal), so a stair's yaw from the camera's forward direction is undefined",
        "rig:ground_plane");
}

// A stair has a riser: an edge above the baseline at a real height (a mat or a patch painted on
// the floor has none). nullopt when the height is a step's.
std::optional<std::string> not_a_step(const StairEstimate& floor_constraint,
                                      const StairOptions& options) {
  if (!floor_constraint.step_height_m) return "no riser edge above the baseline";
  const double h = *floor_constraint.step_height_m;
  if (h < options.min_step_height_m || h > options.max_step_height_m)
    return "the edge above the baseline is not at a step height (" +
           std::to_string(static_cast<int>(std::lround(h * 1000))) + " mm)";
  return std::nullopt;
}

// Stages 6–8 on a chosen baseline: floor-constraint estimate, step check, end-point matching,
// off-floor check, triangulated estimate, combination. Fills `obs` (found or the reason).
// `off_plane_failure`: the off-plane check refused the candidate. A pair that does not fit the
// rig fails that check too (it compares the left image with the floor-warped right one), so the
// stereo check still runs and, when it finds the pair misaligned, names that instead of "on the
// floor plane"; otherwise the off-plane reason stands.
void measure_from_baseline(const StereoRig& rig, const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                           const BaselineChoice& choice, const StairOptions& options,
                           const std::optional<std::string>& off_plane_failure,
                           StairObservation& obs) {
  const features::RefinedLine& B = choice.baseline;
  // Partial: a baseline end at the image (or colour-region) border is not the stair's corner.
  const std::array<Eigen::Vector2d, 2> ends_px{to_distorted_px(rig.left, B.start()),
                                               to_distorted_px(rig.left, B.end())};
  for (const auto& q : ends_px)
    if (!rig.left.contains(q, options.border_margin_px)) obs.partial = true;
  const auto fc = estimate_floor_constraint(rig, B, choice.riser_top, options);
  if (!fc) {
    obs.reason = off_plane_failure.value_or(fc.message());
    return;
  }
  obs.floor_constraint = fc->estimate;
  obs.floor_constraint_sigma = fc->sigma;
  if (const auto why = not_a_step(fc->estimate, options)) {
    obs.reason = off_plane_failure.value_or(*why);
    return;
  }
  const auto t0 = Clock::now();
  const auto& ep = fc->estimate.endpoints_left_m;
  const EndpointMatches matches =
      match_baseline_ends(rig, left_bgr, right_bgr, ends_px, {ep[0].z(), ep[1].z()}, options);
  for (int e = 0; e < 2; ++e)
    if (matches[e]) obs.endpoints_right_px[e] = matches[e]->q_right_px;
  std::vector<Eigen::Vector2d> corners(ends_px.begin(), ends_px.end());
  std::vector<double> depths{ep[0].z(), ep[1].z()};
  if (choice.riser_top)
    for (const auto& q : {choice.riser_top->start(), choice.riser_top->end()}) {
      corners.push_back(to_distorted_px(rig.left, q));
      depths.push_back(0.5 * (ep[0].z() + ep[1].z()));
    }
  const StereoConsistency stereo =
      check_stereo_consistency(rig, left_bgr, right_bgr, corners, depths, options.stereo_check);
  obs.timing.matching_ms = ms_since(t0);
  obs.epipolar_error_px = stereo.median_error_px;
  obs.warnings = stereo.warnings;
  if (stereo.contradicts) {
    obs.reason = stereo.warnings.front();
    return;
  }
  if (off_plane_failure) {
    obs.reason = *off_plane_failure;
    return;
  }
  if (!obs.partial)
    if (const auto off = baseline_off_floor(rig, matches, ends_px, options)) {
      obs.reason = off->message;
      return;
    }
  const auto te = estimate_triangulated(rig, matches, ends_px, choice.riser_top, options);
  if (te) {
    obs.triangulation = te->estimate;
    obs.triangulation_sigma = te->sigma;
  }
  const MethodEstimate combined = combine_estimates(*fc, te);
  obs.combined = combined.estimate;
  obs.uncertainty = combined.sigma;
  obs.found = true;
}

}  // namespace

StairObservation detect_stairs(const StereoRig& rig, const cv::Mat& left_bgr,
                               const cv::Mat& right_bgr, const StairOptions& options) {
  check_inputs(rig, left_bgr, right_bgr);
  const auto t_start = Clock::now();
  StairObservation obs;
  auto not_found = [&](const std::string& why) {
    obs.found = false;
    obs.reason = why;
    obs.timing.total_ms = ms_since(t_start);
    return obs;
  };
  auto t0 = Clock::now();
  const auto candidate = find_colour_candidate(left_bgr, options);
  obs.timing.colour_ms = ms_since(t0);
  if (!candidate) return not_found(candidate.message());
  obs.candidate_px = candidate->region;
  std::optional<std::string> off_plane_failure;
  if (options.require_off_plane) {
    t0 = Clock::now();
    const auto off = check_off_plane(rig, left_bgr, right_bgr, *candidate, options);
    obs.timing.off_plane_ms = ms_since(t0);
    if (!off) off_plane_failure = off.message();
  }
  // Past a failed off-plane check the stages run on only to let the stereo check name a
  // misaligned pair (measure_from_baseline); any other failure reports the off-plane reason.
  auto refused = [&](const std::string& why) { return not_found(off_plane_failure.value_or(why)); };
  t0 = Clock::now();
  const auto contrast = colour_contrast_image(left_bgr, *candidate);
  if (!contrast) return refused(contrast.message());
  const EdgeSet edges = region_edge_points(rig.left, *contrast, candidate->region, options.edges);
  obs.timing.edges_ms = ms_since(t0);
  if (edges.points_ideal_px.size() < 20) return refused("too few edges in the colour region");
  t0 = Clock::now();
  const auto lines = hough_stair_lines(edges, options);
  obs.hough_lines = static_cast<int>(lines.size());
  obs.timing.hough_ms = ms_since(t0);
  if (lines.size() < 2) return refused("fewer than two lines in the colour region");
  t0 = Clock::now();
  const RegionMask stair{candidate->blob_mask, candidate->region};
  auto choice = choose_baseline(rig, edges, lines, stair, options);
  if (!choice) return refused(choice.message());
  obs.family_lines_px = std::move(choice->family);
  obs.baseline_px = segment_px(rig.left, choice->baseline);
  if (choice->riser_top) obs.riser_top_px = segment_px(rig.left, *choice->riser_top);
  obs.timing.lines_ms = ms_since(t0);
  measure_from_baseline(rig, left_bgr, right_bgr, *choice, options, off_plane_failure, obs);
  obs.timing.total_ms = ms_since(t_start);
  return obs;
}

}  // namespace stereoguide::stairs
