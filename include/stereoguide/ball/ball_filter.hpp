#pragma once
// Kalman filter for the ball's 3-D state (METHODS A7: position for grasping; issue 5: velocity,
// short-horizon prediction, gating). Left camera frame (docs/conventions.md), SI units.
//
// Two motion models, chosen by measured performance (tests/ball/ball_filter_test.cpp,
// docs/results/ball.md):
//   constant_velocity      x = (p, v),    white-noise acceleration of spectral density q [m²/s³]:
//                          F = [I dt I; 0 I],  Q = q [dt³/3 I, dt²/2 I; dt²/2 I, dt I]
//   constant_acceleration  x = (p, v, a), white-noise jerk of spectral density q [m²/s⁵]:
//                          Q = q [dt⁵/20, dt⁴/8, dt³/6; dt⁴/8, dt³/3, dt²/2; dt³/6, dt²/2, dt] ⊗ I
// Measurement z = p + noise (covariance R from the stereo fit, floored at measurement_floor_m).
// Gating: a measurement whose innovation ν = z − H x̂ has ν^T S⁻¹ ν > gate_chi2 (S = H P Hᵀ + R;
// default 16.27 = χ²₃ at 99.9 %) is rejected — e.g. a second red object.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace stereoguide::ball {

enum class MotionModel { constant_velocity, constant_acceleration };

struct BallFilterOptions {
  MotionModel model = MotionModel::constant_velocity;
  double process_noise = 1.0;          // q: m²/s³ (CV) or m²/s⁵ (CA)
  double measurement_floor_m = 0.001;  // σ floor added to the stereo covariance
  double initial_velocity_sigma_mps = 1.5;
  double initial_acceleration_sigma_mps2 = 5.0;
  double gate_chi2 = 16.27;
  // Manoeuvre (a bounce, a push): a measurement outside the gate is tried once more after
  // re-opening the velocity — as if the velocity had changed by up to manoeuvre_velocity_sigma_mps
  // (1σ) at the last update, elapsed_s ago (capped at max_manoeuvre_elapsed_s): P_pp += Δt² σ² I,
  // P_pv += Δt σ² I, P_vv += σ² I. A second red object far from the track stays outside.
  // 0: off (plain gate).
  double manoeuvre_velocity_sigma_mps = 0;
  double max_manoeuvre_elapsed_s = 0.1;
};

class BallFilter {
 public:
  explicit BallFilter(const BallFilterOptions& options = {});

  bool initialised() const { return initialised_; }
  void reset() { initialised_ = false; }
  // Starts a track at a measurement (velocity and acceleration zero, with their initial sigmas).
  void initialise(const Eigen::Vector3d& z, const Eigen::Matrix3d& R);
  // Propagates by dt_s ≥ 0. Precondition: initialised().
  void predict(double dt_s);
  // Squared Mahalanobis distance of a measurement from the current prediction.
  double mahalanobis2(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) const;
  bool gate(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) const {
    return mahalanobis2(z, R) <= options_.gate_chi2;
  }
  void update(const Eigen::Vector3d& z, const Eigen::Matrix3d& R);
  // The gate, with the manoeuvre retry (options.manoeuvre_velocity_sigma_mps): true if z is
  // accepted; when it was accepted only as a manoeuvre the covariance has been re-opened (the
  // caller then update()s as usual). elapsed_s: time since the last update.
  bool gate_or_manoeuvre(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double elapsed_s);
  // Would z pass as a manoeuvre (without changing the filter)?
  bool manoeuvre_gate(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double elapsed_s) const;
  // Elastic bounce off the plane x_axis = plane_m: position mirrored, that axis' velocity (and
  // acceleration) reversed, covariance mapped by the same reflection.
  void reflect(int axis, double plane_m);
  // Re-expresses the state in another frame: p ← T_new_old p, v ← R v, a ← R a, P ← G P Gᵀ with
  // G = blockdiag(R, R[, R]), R = T_new_old.linear(). For a camera that moves (a panning head) in
  // a static world: the state stays the ball's motion relative to the world, only its coordinates
  // change, so the camera's own motion is not mistaken for the ball's. Precondition: initialised().
  void transform_frame(const Eigen::Isometry3d& T_new_old);

  Eigen::Vector3d position() const { return x_.head<3>(); }
  Eigen::Vector3d velocity() const { return x_.segment<3>(3); }
  Eigen::Vector3d acceleration() const;  // zero for constant_velocity
  Eigen::Matrix3d position_covariance() const { return P_.topLeftCorner<3, 3>(); }
  // Position after horizon_s under the motion model (no update).
  Eigen::Vector3d predict_position(double horizon_s) const;
  const BallFilterOptions& options() const { return options_; }

 private:
  Eigen::Matrix3d measurement_cov(const Eigen::Matrix3d& R) const;
  BallFilterOptions options_;
  int n_ = 6;
  bool initialised_ = false;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
};

}  // namespace stereoguide::ball
