#pragma once
// Image-plane part of the ball perception (METHODS A7, paper A §III.G): colour blobs, mean-shift
// tracking (CamShift on the colour likelihood), re-detection over the whole image when the
// track is lost, and a sub-pixel silhouette edge from which the centre and radius are fitted (an
// ellipse fit to the edge, not the blob centroid). Pixels follow docs/conventions.md (pixel (0,0)
// is the centre of the top-left pixel).
//
// Sub-pixel edge (refine_blob): from a seed centre c and radius r, N rays at angles θ_k sample the
// linear opponent-colour contrast (ColorModel::contrast) bilinearly every 0.5 px. On each ray the
// steepest drop near r is bracketed by the local inside and outside levels p_in, p_out (±edge_half
// window); the edge is where the profile crosses (p_in + p_out)/2, linearly interpolated. For an
// anti-aliased or symmetrically blurred straight edge this crossing is the true boundary; rays
// that leave the image, end within `border_margin_px` of it, or have contrast below
// `min_contrast` are dropped (ball partly out of view, occlusion), and edges farther than 3 MAD
// from a first circle fit are rejected before the final ellipse fit (fit_ellipse).
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "stereoguide/ball/color_model.hpp"

namespace stereoguide::ball {

// A connected colour region: seed for refine_blob.
struct BlobCandidate {
  Eigen::Vector2d center_px;  // centre of the ellipse fitted to the region's outer contour
  double radius_px = 0;       // mean semi-axis of that ellipse
  double area_px = 0;
  double fill_ratio = 0;  // area / (π · a · b): ≈ 1 for a disc, lower for odd shapes
  cv::Rect box;
};

struct BlobSearchOptions {
  double min_area_px = 25;
  double min_fill_ratio = 0.6;
  double max_aspect = 3.0;  // ellipse major/minor (a ball cut by the image border is elongated)
  int max_candidates = 6;   // largest first
};

// Connected components of the colour mask inside `roi` (clipped to the image), largest first.
std::vector<BlobCandidate> find_blobs(const ColorModel& model, const cv::Mat& bgr,
                                      const cv::Rect& roi, const BlobSearchOptions& options = {});

// One mean-shift tracking step (cv::CamShift, Bradski 1998) from the previous
// window on the likelihood of a search region twice its size; then the region under the converged
// window is turned into a candidate. nullopt if the likelihood mass in the window is below
// min_area_px (track lost).
std::optional<BlobCandidate> camshift_step(const ColorModel& model, const cv::Mat& bgr,
                                           const cv::Rect& window,
                                           const BlobSearchOptions& options = {});

struct EdgeOptions {
  // N = clamp(rays_per_px · 2π r, min, max). The cap binds from r ≈ 14 px on (a 5 cm ball nearer
  // than 2 m): a near ball has more edge than the centre needs (its noise falls as 1/√N from an
  // already small per-edge error), and the rays are the largest share of the step's cost (≈ 35 %
  // at 0.8 m; 360 → 180 rays once took a step from 1.75 to 1.18 ms, docs/results/ball.md).
  int min_rays = 24, max_rays = 180;
  double rays_per_px = 2.0;
  // Gaussian smoothing of the contrast image before sampling: averages pixel noise; a symmetric
  // blur does not move a straight edge's half-level crossing (a disc's shrinks by ≈ σ²/2r, which
  // changes the radius, not the centre).
  double smooth_sigma_px = 1.0;
  double edge_half_px = 2.5;  // ± window that brackets the steepest drop
  double min_contrast = 15;   // p_in − p_out in contrast units (grey levels)
  double border_margin_px = 1.5;
  double search_lo = 0.6, search_hi = 1.4;  // steepest drop searched in [lo·r, hi·r + 2]
  int min_edges = 10;
};

struct BlobObservation {
  Eigen::Vector2d center_px;  // centre of the ellipse fitted to the sub-pixel edge
  double radius_px = 0;       // mean semi-axis
  cv::RotatedRect ellipse;
  std::vector<Eigen::Vector2d> edge_px;  // sub-pixel silhouette points used in the fit
  double coverage = 0;                   // edges kept / rays cast (1 = whole silhouette visible)
  double fit_rms_px = 0;                 // RMS distance of the edges from the fitted circle
  bool touches_border = false;           // some rays were dropped at the image border
  cv::Rect window() const;               // bounding box of the ellipse, for the next CamShift step
};

// Least-squares ellipse through points: the conic A u² + B v² + C uv + D u + E v = 1 (points
// centred and scaled) for the centre, then the quadratic part refitted with the centre fixed for
// the axes and orientation — the estimator of cv::fitEllipse, here on 5×5 and 3×3 normal
// equations instead of an n×5 SVD (2 µs instead of 22 µs on 180 points). cv::fitEllipseDirect,
// which refine_blob used before, gives the same centre and axes within 0.02 px on ball-like
// silhouettes (OpenCV 4.6 often falls back to this estimator inside it);
// tests/ball/blob_tracker_test.cpp compares with both. The RotatedRect's `width` is the axis along
// `angle` (degrees from +u towards +v). nullopt with fewer than 6 points or when the conic is not
// an ellipse (collinear points, a short arc).
std::optional<cv::RotatedRect> fit_ellipse(const std::vector<Eigen::Vector2d>& pts);

// Sub-pixel edge and ellipse fit around a seed; nullopt if fewer than min_edges edges survive.
std::optional<BlobObservation> refine_blob(const ColorModel& model, const cv::Mat& bgr,
                                           const Eigen::Vector2d& seed_center_px,
                                           double seed_radius_px, const EdgeOptions& options = {});

}  // namespace stereoguide::ball
