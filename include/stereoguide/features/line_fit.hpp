#pragma once
// Line families and sub-pixel line refinement (METHODS A4–A5, paper A §III.E). Hough cells are
// too coarse for measurement; every chosen line is refitted by total least squares to the edge
// points near it. Pixels: docs/conventions.md.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "stereoguide/features/hough.hpp"

namespace stereoguide::features {

// A refined line n · q = c (|n| = 1) with the support that produced it.
struct RefinedLine {
  Eigen::Vector2d normal;     // unit
  double offset_px = 0;       // c
  Eigen::Vector2d centroid;   // mean of the inliers (on the line up to rounding)
  Eigen::Vector2d direction;  // unit, n rotated by +90°: (−n_y, n_x)
  double t_min = 0,
         t_max = 0;  // extent of the longest contiguous inlier run along direction, from centroid
  int inliers = 0;
  double rms_px = 0;                // perpendicular residual RMS
  double sigma_offset_px = 0;       // 1σ of the offset at the centroid: rms / √N
  double sigma_angle_rad = 0;       // 1σ of the angle: rms / √(Σ t²)
  std::vector<int> inlier_indices;  // into the points given to refine_line

  Eigen::Vector2d point_at(double t) const { return centroid + t * direction; }
  Eigen::Vector2d start() const { return point_at(t_min); }
  Eigen::Vector2d end() const { return point_at(t_max); }
  double length_px() const { return t_max - t_min; }
  double distance_px(const Eigen::Vector2d& q) const { return normal.dot(q) - offset_px; }
};

struct RefineOptions {
  double initial_band_px = 2.5;  // points within this distance of the Hough line seed the fit
  double final_band_px = 1.0;    // the fit is iterated on points within this distance
  int iterations = 3;
  double max_gap_px = 6;  // a gap longer than this along the line ends a run
  int min_inliers = 10;
  // When gradient directions are given, a point must have |g · n| ≥ this (edge across the line).
  double min_gradient_alignment = 0.8;
};

// Total-least-squares refit of `line` to `points` (optionally with unit gradient directions, same
// size). The returned line keeps only the longest contiguous run. nullopt if fewer than
// min_inliers points support it.
std::optional<RefinedLine> refine_line(const std::vector<Eigen::Vector2d>& points,
                                       const HoughLine& line, const RefineOptions& options = {},
                                       const std::vector<Eigen::Vector2d>* gradient_dirs = nullptr);

// TLS fit of a line to points (all of them). Precondition: at least 2 distinct points.
RefinedLine fit_line_tls(const std::vector<Eigen::Vector2d>& points);

// Greedy grouping of lines whose directions differ by at most angle_tol_rad (wrap-aware); each
// family holds indices into `lines`, strongest first; families sorted by size, then total votes.
std::vector<std::vector<int>> group_line_families(const std::vector<HoughLine>& lines,
                                                  double angle_tol_rad);

}  // namespace stereoguide::features
