#pragma once
// Stair detection and measurement (METHODS A3–A5, paper A §III.C–F). Pipeline:
//  1. colour candidates (HSV range, green by default) in the left image; the largest blob;
//  2. optionally required to be off the floor plane (METHODS A3 warp difference around the blob);
//  3. Gaussian + Canny on the colour-contrast image of the blob's region (the stair's chroma
//     direction, so grey floor texture is suppressed while riser/tread shading remains), sub-pixel
//     edge points, undistorted to the left camera's ideal pixels (only these points are
//     undistorted);
//  4. standard Hough with the enhanced peak detector (METHODS A4);
//  5. baseline = the longest near-horizontal line with the stair colour just above and none just
//     below (where the first riser meets the floor); its riser top = the nearest line above it
//     within family_angle_tol_deg of its angle with the colour on both sides; every used line is
//     refitted by TLS (sub-pixel);
//  6. baseline end points = ends of its contiguous edge support; matched in the right image by ROI
//     SAD along the epipolar curve (sub-pixel parabola) and triangulated;
//  7. distance and yaw from the floor constraint (rays of the refined baseline ∩ ground plane) and
//     from the triangulated end points; step height = the next parallel line above the baseline
//     (the first riser's top edge) intersected with the riser plane (vertical through the
//     baseline); a combined inverse-variance estimate with 1σ uncertainties.
// Frames and pixels: docs/conventions.md. Metres and degrees in the names.
#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/features/edges.hpp"
#include "stereoguide/features/hough.hpp"
#include "stereoguide/features/line_fit.hpp"
#include "stereoguide/features/sad_matcher.hpp"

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
  features::EdgeOptions edges{1.0, 15, 40};
  features::HoughOptions hough{1.0, 0.75 * 3.14159265358979323846 / 180.0, 25, 0.02, 2, 40, 1.0,
                               0.5};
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
  features::SadOptions sad{7, 0.3, 30.0, 1.0, 0.98};
  double matching_sigma_px = 0.25;      // assumed 1σ of a SAD match (triangulation uncertainty)
  double max_baseline_height_m = 0.06;  // triangulated baseline must lie this close to the floor
  double min_step_height_m = 0.03;      // the first riser must be at least this tall …
  double max_step_height_m = 0.40;      // … and at most this
  double border_margin_px = 3;          // a baseline end this close to the image border is partial
  // Hough voting restricted to θ within this angle of each edge point's gradient
  // (features/hough.hpp); ≥ 90 is the standard full-θ transform. Same accumulator for both
  // peak detectors.
  double hough_gradient_window_deg = 15;
};

// One measurement method's result (METHODS A5; paper A Fig. 12 compares them).
struct StairEstimate {
  std::array<Eigen::Vector3d, 2> endpoints_left_m;  // ordered by left-image u
  double distance_m = 0;
  double yaw_deg = 0;
  std::optional<double> step_height_m;
};

struct StairUncertainty {  // 1σ
  double distance_m = 0;
  double yaw_deg = 0;
  std::optional<double> step_height_m;
};

struct LineSegmentPx {  // distorted left-image pixels, for drawing
  Eigen::Vector2d a, b;
};

struct StairTiming {
  double colour_ms = 0, off_plane_ms = 0, edges_ms = 0, hough_ms = 0, lines_ms = 0, matching_ms = 0,
         total_ms = 0;
};

struct StairObservation {
  bool found = false;
  std::string reason;      // why not found (empty when found)
  bool partial = false;    // baseline touches the image border: only what is measurable
  StairEstimate combined;  // the reported values (DESIGN.md `stairs` keys)
  StairUncertainty uncertainty;
  std::optional<StairEstimate> floor_constraint;
  std::optional<StairEstimate> triangulation;
  StairUncertainty floor_constraint_sigma, triangulation_sigma;
  // Image evidence, distorted left pixels.
  cv::Rect candidate_px;
  std::vector<LineSegmentPx>
      family_lines_px;  // lines near-parallel to the baseline (riser-top candidates)
  std::optional<LineSegmentPx> baseline_px;
  std::optional<LineSegmentPx> riser_top_px;
  std::array<std::optional<Eigen::Vector2d>, 2> endpoints_right_px;
  int hough_lines = 0;
  StairTiming timing;
};

// Throws Error if the rig has no ground plane (with how to add one) or the images do not have the
// rig's size. Images BGR CV_8UC3.
StairObservation detect_stairs(const StereoRig& rig, const cv::Mat& left_bgr,
                               const cv::Mat& right_bgr, const StairOptions& options = {});

// The left image with the candidate region, family lines, baseline, end points and measurements.
cv::Mat draw_stair_overlay(const cv::Mat& left_bgr, const StairObservation& obs);

// From two floor points (left frame) and the ground plane: distance along the floor from the point
// under the camera to the line through them (perpendicular), and the yaw of the line's normal
// pointing away from the camera, counter-clockwise seen from above, from the camera's forward
// direction projected on the floor (DESIGN.md `stairs`).
struct FloorLineMeasure {
  double distance_m = 0;
  double yaw_deg = 0;
  Eigen::Vector3d normal_away_left;  // unit, in the floor plane
};
FloorLineMeasure measure_floor_line(const GroundPlane& ground, const Eigen::Vector3d& a_left,
                                    const Eigen::Vector3d& b_left);

}  // namespace stereoguide::stairs
