#include "stereoguide/handeye/image_robot_map.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::handeye {

ImageRobotMap::ImageRobotMap(const Eigen::Matrix3d& M_px_per_m, const MapOptions& options)
    : M_(M_px_per_m),
      P_(Eigen::Matrix3d::Identity() * options.initial_covariance_per_m2),
      options_(options) {
  SG_EXPECTS(M_px_per_m.allFinite());
}

std::optional<ImageRobotMap> ImageRobotMap::from_moves(const std::vector<MapMove>& moves,
                                                       const MapOptions& options) {
  if (moves.size() < 3) return std::nullopt;
  Eigen::Matrix3d DDt = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d EDt = Eigen::Matrix3d::Zero();
  for (const MapMove& m : moves) {
    DDt += m.d_base_m * m.d_base_m.transpose();
    EDt += m.de_px * m.d_base_m.transpose();
  }
  // The moves must span 3-D: DDᵀ well conditioned.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd_d(DDt);
  const Eigen::Vector3d sd = svd_d.singularValues();
  if (!(sd(2) > 1e-6 * sd(0)) || sd(0) <= 0) return std::nullopt;
  const Eigen::Matrix3d A = EDt * DDt.inverse();  // A = −M
  ImageRobotMap map(-A, options);
  if (!map.M_.allFinite() || !map.well_conditioned()) return std::nullopt;
  // Start RLS with the information of the probes: P = (D Dᵀ)⁻¹.
  map.P_ = DDt.inverse();
  return map;
}

double ImageRobotMap::rcond() const {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M_);
  const Eigen::Vector3d s = svd.singularValues();
  return s(0) > 0 ? s(2) / s(0) : 0.0;
}

std::optional<Eigen::Vector3d> ImageRobotMap::solve(const Eigen::Vector3d& e_px) const {
  if (!well_conditioned()) return std::nullopt;
  const Eigen::Vector3d w = M_.partialPivLu().solve(e_px);
  if (!w.allFinite()) return std::nullopt;
  return w;
}

void ImageRobotMap::update(const MapMove& move, MapUpdate method) {
  const Eigen::Vector3d& d = move.d_base_m;
  const double dd = d.squaredNorm();
  if (method == MapUpdate::none || dd <= 0) return;
  Eigen::Matrix3d A = -M_;
  const Eigen::Vector3d r = move.de_px - A * d;  // prediction error of Δe
  if (method == MapUpdate::broyden) {
    A += r * d.transpose() / dd;
  } else {
    // Huber weight ω on the prediction error: 1 inside huber_px, huber/|r| outside.
    const double rn = r.norm();
    const double w = rn <= options_.huber_px ? 1.0 : options_.huber_px / rn;
    const double lambda = options_.rls_forgetting;
    const Eigen::Vector3d Pd = P_ * d;
    const Eigen::Vector3d K = Pd / (lambda / w + d.dot(Pd));
    A += r * K.transpose();
    P_ = (P_ - K * Pd.transpose()) / lambda;
    P_ = 0.5 * (P_ + P_.transpose()).eval();
  }
  const Eigen::Matrix3d M_new = -A;
  if (M_new.allFinite()) M_ = M_new;
}

void ImageRobotMap::apply_zoom(double k) {
  SG_EXPECTS(k > 0 && std::isfinite(k));
  M_ *= k;
}

const char* to_string(MapUpdate method) {
  switch (method) {
    case MapUpdate::none:
      return "none";
    case MapUpdate::broyden:
      return "broyden";
    case MapUpdate::rls:
      return "rls";
  }
  return "?";
}

std::optional<MapUpdate> map_update_from_string(const std::string& name) {
  if (name == "none") return MapUpdate::none;
  if (name == "broyden") return MapUpdate::broyden;
  if (name == "rls") return MapUpdate::rls;
  return std::nullopt;
}

}  // namespace stereoguide::handeye
