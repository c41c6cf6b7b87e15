#pragma once
// Standard Hough transform over (ρ, θ) and two peak detectors (METHODS A4, paper A §III.E, Fig. 6,
// Eq. 12). A line is  u cos θ + v sin θ = ρ  in the coordinates of the voting points (pixels,
// docs/conventions.md), θ ∈ [0, π), ρ ∈ [−ρ_max, ρ_max].
//
// θ wrap-around: (ρ, θ) and (−ρ, θ − π) are the same line, so the cell just past θ = π − Δθ is the
// cell at θ = 0 with ρ mirrored. The ρ grid is symmetric (ρ_i = (i − c)Δρ, c = (N_ρ − 1)/2) so the
// mirror of row i is row N_ρ − 1 − i; both detectors use this neighbourhood, and peaks closer than
// the suppression window across the seam are one line.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "stereoguide/core/angles.hpp"

namespace stereoguide::features {

struct HoughLine {
  double rho_px = 0;
  double theta_rad = 0;  // [0, π)
  int votes = 0;
  double score = 0;  // detector response (votes for NMS, r for the enhanced detector)

  Eigen::Vector2d normal() const;  // (cos θ, sin θ)
  // Signed distance of a point from the line (px).
  double distance_px(const Eigen::Vector2d& q) const { return normal().dot(q) - rho_px; }
};

struct HoughOptions {
  double rho_resolution_px = 1.0;
  double theta_resolution_rad = 0.5 * kDeg;
  int min_votes = 30;  // a peak cell needs at least this many votes
  // Enhanced detector: a peak's r must be at least this fraction of the largest r.
  double min_response_ratio = 0.1;
  int suppression_cells = 2;  // half-size of the window in which only the strongest peak survives
  int max_lines = 64;
  // A line never appears twice: candidates are accepted strongest first, each only if at least
  // min_votes voting points within claim_band_px of it (and min_unclaimed_fraction of those) are
  // not already claimed by an accepted line. This removes the butterfly's side lobes and the
  // second copy of a line across the θ seam, for both detectors alike.
  double claim_band_px = 1.0;
  double min_unclaimed_fraction = 0.5;
};

class HoughAccumulator {
 public:
  // ρ_max is the largest |ρ| any voting point can produce (e.g. the image diagonal plus margin).
  HoughAccumulator(double rho_max_px, const HoughOptions& options = {});

  // Points are kept (for the claim test of the peak detectors).
  void vote(const std::vector<Eigen::Vector2d>& points);
  // Gradient-restricted voting: each point votes only for θ within ±window_rad of its gradient
  // direction (unit vectors, same size as points; a line's normal is its edge points' gradient,
  // up to sign), with θ folded into [0, π) and ρ following. Peaks are the same cells as with
  // full voting for lines whose points' gradients lie within the window; the accumulator away
  // from them (the far arms of the butterflies) stays empty, and the cost drops by
  // π / (2 window). window_rad ≥ π/2 is the standard transform.
  void vote(const std::vector<Eigen::Vector2d>& points,
            const std::vector<Eigen::Vector2d>& gradient_dirs, double window_rad);
  // Every non-zero pixel of a CV_8U edge map votes at its integer (u, v).
  void vote_edge_map(const cv::Mat& edges);

  int rho_bins() const { return votes_.rows; }
  int theta_bins() const { return votes_.cols; }
  double rho_of(int i) const { return (i - 0.5 * (votes_.rows - 1)) * options_.rho_resolution_px; }
  double theta_of(int j) const { return j * theta_step_; }
  const cv::Mat& votes() const { return votes_; }  // CV_32S, rows ρ, cols θ
  int votes_at(int i, int j) const { return votes_.at<int>(i, j); }

  // Value at (i, j) with θ wrap-around (j < 0 or j ≥ N_θ folds with ρ mirrored); 0 outside in ρ.
  int wrapped(int i, int j) const;

  // Enhanced response r = Σ_{m≠5} (z5 − z_m) c_m with c_m = 1 edge-adjacent, cos 45° diagonal,
  // r < 0 → 0 (METHODS A4, paper A Eq. 12 (interpretation)). CV_64F, same shape as votes().
  cv::Mat enhanced_response() const;

  // Peaks = local maxima of r inside the suppression window, r ≥ min_response_ratio·max r and
  // z ≥ min_votes; strongest first.
  std::vector<HoughLine> peaks_enhanced() const;
  // Plain non-maximum suppression on the raw votes (OpenCV HoughLines behaviour): z ≥ min_votes
  // and z the maximum of its suppression window; strongest first.
  std::vector<HoughLine> peaks_nms() const;

 private:
  // score(i, j): the detector's value at an in-range cell; candidates: cells (i·N_θ + j) with
  // votes ≥ min_votes, in raster order.
  template <class Score>
  std::vector<HoughLine> select_peaks(const Score& score, double min_score,
                                      const std::vector<int>& candidates) const;
  std::vector<int> cells_with_min_votes() const;
  cv::Mat enhanced_response(double* max_response) const;
  double response_at(int i, int j) const;  // enhanced response of one cell
  HoughOptions options_;
  double theta_step_ = 0;
  cv::Mat votes_;
  std::vector<double> cos_, sin_;
  std::vector<Eigen::Vector2d> points_;
};

// Same line (wrap-aware): |Δθ| ≤ angle_tol after folding θ into the other's half-turn, and
// |Δρ| ≤ rho_tol_px with ρ mirrored when folded.
bool same_line(const HoughLine& a, const HoughLine& b, double angle_tol_rad, double rho_tol_px);

// Angle between two line directions in [0, π/2].
double line_angle_difference_rad(double theta_a, double theta_b);

}  // namespace stereoguide::features
