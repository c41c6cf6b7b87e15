#pragma once
// The image-to-robot map of METHODS B2 (paper B Eq. 3–5):
//
//   e ≈ M w,   e = pseudo-3D image error (px),  w = p_target − p_reference (robot base frame, m)
//
// so moving the reference point by d (target fixed) changes e by Δe = −M d, and the command that
// cancels e is d = M⁻¹ e. M (3×3, px/m) is estimated online without calibration:
//  - from_moves: n ≥ 3 known reference moves d_i with observed Δe_i (three orthogonal ones, as the
//    paper): −M = ΔE Dᵀ (D Dᵀ)⁻¹ (exact for three, least squares for more);
//  - Broyden rank-one update after each move: A ← A + (Δe − A d) dᵀ / (dᵀ d), A = −M;
//  - recursive least squares with forgetting λ and a Huber weight on the prediction error
//    (the robust variant): K = P d / (λ/ω + dᵀ P d), A ← A + (Δe − A d) Kᵀ, P ← (P − K dᵀ P)/λ;
//  - zoom (B Eq. 5): after f → f′ every component of e scales by k = f′/f, so M ← k M.
// Conditioning: the map refuses to invert itself when its reciprocal condition number
// σ_min/σ_max is below `min_rcond` (a near-singular M would turn pixel noise into a wild move).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace stereoguide::handeye {

enum class MapUpdate { none, broyden, rls };

struct MapOptions {
  double min_rcond = 0.02;
  double rls_forgetting = 0.9;             // λ
  double huber_px = 1.0;                   // RLS: prediction errors beyond this are down-weighted
  double initial_covariance_per_m2 = 1e4;  // RLS: P = I · this (m⁻²; ≈ 1/(1 cm)²)
};

// One observed move of the reference point.
struct MapMove {
  Eigen::Vector3d d_base_m;  // commanded reference displacement (robot base frame)
  Eigen::Vector3d de_px;     // observed change of the pseudo error e
};

class ImageRobotMap {
 public:
  // nullopt if fewer than three moves or if the moves do not span 3-D (or the result is singular).
  static std::optional<ImageRobotMap> from_moves(const std::vector<MapMove>& moves,
                                                 const MapOptions& options = {});
  explicit ImageRobotMap(const Eigen::Matrix3d& M_px_per_m, const MapOptions& options = {});

  const Eigen::Matrix3d& M() const { return M_; }
  // σ_min / σ_max of M.
  double rcond() const;
  bool well_conditioned() const { return rcond() >= options_.min_rcond; }

  // w = M⁻¹ e (metres, base frame); nullopt when M is near-singular.
  std::optional<Eigen::Vector3d> solve(const Eigen::Vector3d& e_px) const;
  // The e that a separation w should produce.
  Eigen::Vector3d predict(const Eigen::Vector3d& w_m) const { return M_ * w_m; }

  // Feedback update from one move (Δe = −M d). `method` none leaves M unchanged.
  void update(const MapMove& move, MapUpdate method);
  // B Eq. 5: focal length changed by k = f′/f.
  void apply_zoom(double k);

 private:
  Eigen::Matrix3d M_;
  Eigen::Matrix3d P_;  // RLS covariance (m⁻² scaled)
  MapOptions options_;
};

const char* to_string(MapUpdate method);
std::optional<MapUpdate> map_update_from_string(const std::string& name);

}  // namespace stereoguide::handeye
