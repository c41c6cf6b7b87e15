#include "stereoguide/ball/ball_filter.hpp"

#include <Eigen/Dense>
#include <algorithm>

#include "stereoguide/core/error.hpp"

namespace stereoguide::ball {

BallFilter::BallFilter(const BallFilterOptions& options)
    : options_(options), n_(options.model == MotionModel::constant_velocity ? 6 : 9) {
  x_ = Eigen::VectorXd::Zero(n_);
  P_ = Eigen::MatrixXd::Identity(n_, n_);
}

Eigen::Matrix3d BallFilter::measurement_cov(const Eigen::Matrix3d& R) const {
  const double f = options_.measurement_floor_m;
  return R + f * f * Eigen::Matrix3d::Identity();
}

void BallFilter::initialise(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) {
  x_.setZero();
  x_.head<3>() = z;
  P_.setZero();
  P_.topLeftCorner<3, 3>() = measurement_cov(R);
  const double sv = options_.initial_velocity_sigma_mps;
  P_.block<3, 3>(3, 3) = sv * sv * Eigen::Matrix3d::Identity();
  if (n_ == 9) {
    const double sa = options_.initial_acceleration_sigma_mps2;
    P_.block<3, 3>(6, 6) = sa * sa * Eigen::Matrix3d::Identity();
  }
  initialised_ = true;
}

void BallFilter::predict(double dt) {
  SG_EXPECTS(initialised_ && dt >= 0);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(n_, n_);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n_, n_);
  const double q = options_.process_noise;
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
  F.block<3, 3>(0, 3) = dt * I;
  if (n_ == 6) {
    Q.block<3, 3>(0, 0) = q * dt3 / 3 * I;
    Q.block<3, 3>(0, 3) = Q.block<3, 3>(3, 0) = q * dt2 / 2 * I;
    Q.block<3, 3>(3, 3) = q * dt * I;
  } else {
    F.block<3, 3>(0, 6) = 0.5 * dt2 * I;
    F.block<3, 3>(3, 6) = dt * I;
    const double c[3][3] = {
        {dt5 / 20, dt4 / 8, dt3 / 6}, {dt4 / 8, dt3 / 3, dt2 / 2}, {dt3 / 6, dt2 / 2, dt}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Q.block<3, 3>(3 * i, 3 * j) = q * c[i][j] * I;
  }
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + Q;
}

double BallFilter::mahalanobis2(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) const {
  SG_EXPECTS(initialised_);
  const Eigen::Vector3d nu = z - x_.head<3>();
  const Eigen::Matrix3d S = P_.topLeftCorner<3, 3>() + measurement_cov(R);
  return nu.dot(S.ldlt().solve(nu));
}

void BallFilter::update(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) {
  SG_EXPECTS(initialised_);
  const Eigen::Vector3d nu = z - x_.head<3>();
  const Eigen::Matrix3d S = P_.topLeftCorner<3, 3>() + measurement_cov(R);
  // K = P Hᵀ S⁻¹ with H = [I 0 …]: P Hᵀ is the first three columns of P.
  const Eigen::MatrixXd PHt = P_.leftCols<3>();
  const Eigen::MatrixXd K = S.ldlt().solve(PHt.transpose()).transpose();
  x_ += K * nu;
  // Joseph form keeps P symmetric positive definite.
  Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(n_, n_);
  IKH.leftCols<3>() -= K;
  P_ = IKH * P_ * IKH.transpose() + K * measurement_cov(R) * K.transpose();
}

namespace {
// Covariance increment of a velocity change of σ² I, Δt ago (see BallFilterOptions).
Eigen::MatrixXd manoeuvre_increment(int n, double sigma, double dt) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  const double s2 = sigma * sigma;
  D.block<3, 3>(0, 0) = dt * dt * s2 * I;
  D.block<3, 3>(0, 3) = D.block<3, 3>(3, 0) = dt * s2 * I;
  D.block<3, 3>(3, 3) = s2 * I;
  return D;
}
}  // namespace

bool BallFilter::manoeuvre_gate(const Eigen::Vector3d& z, const Eigen::Matrix3d& R,
                                double elapsed_s) const {
  SG_EXPECTS(initialised_);
  if (!(options_.manoeuvre_velocity_sigma_mps > 0)) return false;
  const double dt = std::clamp(elapsed_s, 0.0, options_.max_manoeuvre_elapsed_s);
  const Eigen::MatrixXd P = P_ + manoeuvre_increment(n_, options_.manoeuvre_velocity_sigma_mps, dt);
  const Eigen::Vector3d nu = z - x_.head<3>();
  const Eigen::Matrix3d S = P.topLeftCorner<3, 3>() + measurement_cov(R);
  return nu.dot(S.ldlt().solve(nu)) <= options_.gate_chi2;
}

bool BallFilter::gate_or_manoeuvre(const Eigen::Vector3d& z, const Eigen::Matrix3d& R,
                                   double elapsed_s) {
  if (gate(z, R)) return true;
  if (!manoeuvre_gate(z, R, elapsed_s)) return false;
  const double dt = std::clamp(elapsed_s, 0.0, options_.max_manoeuvre_elapsed_s);
  P_ += manoeuvre_increment(n_, options_.manoeuvre_velocity_sigma_mps, dt);
  return true;
}

void BallFilter::reflect(int axis, double plane_m) {
  SG_EXPECTS(initialised_ && axis >= 0 && axis < 3);
  Eigen::VectorXd g = Eigen::VectorXd::Ones(n_);
  for (int i = 0; i < n_ / 3; ++i) g(3 * i + axis) = -1;
  x_ = g.asDiagonal() * x_;
  x_(axis) += 2 * plane_m;
  P_ = g.asDiagonal() * P_ * g.asDiagonal();
}

void BallFilter::transform_frame(const Eigen::Isometry3d& T_new_old) {
  SG_EXPECTS(initialised_);
  const Eigen::Matrix3d R = T_new_old.linear();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n_, n_);
  for (int i = 0; i < n_ / 3; ++i) G.block<3, 3>(3 * i, 3 * i) = R;
  x_ = G * x_;
  x_.head<3>() += T_new_old.translation();
  P_ = G * P_ * G.transpose();
}

Eigen::Vector3d BallFilter::acceleration() const {
  return n_ == 9 ? Eigen::Vector3d(x_.segment<3>(6)) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d BallFilter::predict_position(double h) const {
  return position() + h * velocity() + 0.5 * h * h * acceleration();
}

}  // namespace stereoguide::ball
