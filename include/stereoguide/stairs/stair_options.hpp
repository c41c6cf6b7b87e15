#pragma once
// The stair detector's options (stairs/stair_detector.hpp; docs/stairs.md): one struct for every
// stage, each field beside the reason for its value.
#include <opencv2/core.hpp>
#include <string>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/features/edges.hpp"
#include "stereoguide/features/hough.hpp"
#include "stereoguide/features/line_fit.hpp"
#include "stereoguide/features/sad_matcher.hpp"
#include "stereoguide/stairs/stereo_consistency.hpp"

namespace stereoguide::stairs {

// Which Hough peak detector seeds the lines (METHODS A4 asks to compare them).
enum class PeakDetector { enhanced, nms };

struct StairOptions {
  PeakDetector peak_detector = PeakDetector::enhanced;
  // OpenCV HSV: H in [0, 180), S and V in [0, 255]. Default: green. A low hue above the high one
  // is a range through 0 (red: low 170, high 10 is H ≥ 170 or H ≤ 10).
  cv::Scalar hsv_low{35, 70, 30};
  cv::Scalar hsv_high{90, 255, 255};
  int min_blob_area_px = 300;
  bool require_off_plane = true;         // the blob must stand off the floor (METHODS A3)
  double min_off_plane_fraction = 0.01;  // off-plane pixels near the blob / blob area
  features::EdgeOptions edges{.gaussian_sigma_px = 1.0, .canny_low = 15, .canny_high = 40};
  features::HoughOptions hough{.rho_resolution_px = 1.0,
                               .theta_resolution_rad = 0.75 * kPi / 180.0,
                               .min_votes = 25,
                               .min_response_ratio = 0.02,
                               .suppression_cells = 2,
                               .max_lines = 40,
                               .claim_band_px = 1.0,
                               .min_unclaimed_fraction = 0.5};
  features::RefineOptions refine{};
  // 1σ of the riser top's sub-pixel position that does not average out along the line as the
  // fit's rms/√N does: that edge is riser against tread, two shades of the stair's colour, which
  // the colour projection (scaled for stair against floor) renders with low, shading-dependent
  // contrast. Added in quadrature to its offset in the step-height uncertainty. On 50 rendered
  // stairs at 1–3.6 m the height errors were 0.1–0.5 mm, biased low, and error/σ had an RMS of 3.2
  // with the baseline's terms but without this one (1.05 with it; the baseline, stair against
  // floor, needs none: distance error/σ RMS 1.1).
  double riser_top_systematic_px = 0.02;
  double family_angle_tol_deg = 4.0;
  // When no riser top is within family_angle_tol_deg of the baseline (a near stair in strong
  // perspective): lines up to this far off its angle that point at the vanishing point of the
  // baseline's 3D direction within vanishing_point_tol_deg.
  double perspective_angle_tol_deg = 15.0;
  double vanishing_point_tol_deg = 1.5;
  // The baseline is the longest candidate whose riser top spans at least this fraction of it along
  // the stair's width (a stair's side face, seen beyond ~45° of yaw, has a longer bottom edge but
  // only one tread's length of edge above it); the longest candidate if none does.
  double min_riser_top_coverage = 0.7;
  // A riser-top candidate must span at least this fraction of its baseline (else it is an edge of
  // the colour beside it, not above it).
  double min_riser_top_overlap = 0.3;
  double side_probe_px = 4.0;  // colour probed this far on either side of a candidate line
  features::SadOptions sad{.half_window_px = 7,
                           .min_depth_m = 0.3,
                           .max_depth_m = 30.0,
                           .step_px = 1.0,
                           .max_cost_ratio = 0.98};
  double matching_sigma_px = 0.25;      // assumed 1σ of a SAD match (triangulation uncertainty)
  double max_baseline_height_m = 0.06;  // triangulated baseline must lie this close to the floor
  double min_step_height_m = 0.03;      // the first riser must be at least this tall …
  double max_step_height_m = 0.40;      // … and at most this
  double border_margin_px = 3;          // a baseline end this close to the image border is partial
  // Hough voting restricted to θ within this angle of each edge point's gradient
  // (features/hough.hpp); ≥ 90 is the standard full-θ transform. Same accumulator for both
  // peak detectors.
  double hough_gradient_window_deg = 15;
  // The right image as witness of the rig (stairs/stereo_consistency.hpp): warnings, and no stair
  // reported when its corners lie rows off their epipolar lines.
  StereoConsistencyOptions stereo_check{};
};

// Checks a stair colour range (StairOptions::hsv_low/hsv_high): each bound in OpenCV's HSV ranges
// (H 0–180, S and V 0–255), low S and V not above the high ones, and a hue range through 0 (low H
// above high H) no wider than half the hue circle — a wider one is more likely swapped bounds
// (90..35 would be every hue but green's) than a colour. Throws Error naming `where`.
void validate_colour_range(const cv::Scalar& hsv_low, const cv::Scalar& hsv_high,
                           const std::string& where);

}  // namespace stereoguide::stairs
