// Kalman filter on the simulator's random-acceleration ball (sim::BallMotion) with stereo-like
// measurement noise: constant velocity vs constant acceleration, measured (docs/results/ball.md).
#include "stereoguide/ball/ball_filter.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "stereoguide/sim/ball_motion.hpp"

namespace stereoguide::ball::testing {
namespace {

struct Scores {
  double measurement_rms_m = 0, position_rms_m = 0, velocity_rms_mps = 0, prediction_rms_m = 0;
};

// 30 Hz, 12 s, σ = (1, 1, 3) mm (depth is the noisy axis of stereo), prediction horizon 0.2 s.
Scores run(const BallFilterOptions& options, std::uint64_t seed, double speed_mps) {
  sim::BallMotionOptions mo;
  mo.speed_mps = speed_mps;
  mo.accel_sigma_mps2 = 1.0;
  mo.seed = seed;
  sim::BallMotion ball(mo);
  BallFilter filter(options);
  std::mt19937_64 rng(seed + 1000);
  std::normal_distribution<double> n01;
  const Eigen::Vector3d sigma(0.001, 0.001, 0.003);
  const Eigen::Matrix3d R = sigma.array().square().matrix().asDiagonal();
  const double dt = 1.0 / 30, horizon = 0.2;
  const int frames = 360, burn_in = 30, horizon_frames = 6;
  std::vector<Eigen::Vector3d> truth, vel, preds;
  Scores s;
  int n = 0, np = 0;
  for (int k = 0; k < frames; ++k) {
    if (k > 0) ball.step(dt);
    truth.push_back(ball.center_world());
    vel.push_back(ball.velocity_world());
    const Eigen::Vector3d z =
        ball.center_world() +
        Eigen::Vector3d(sigma.x() * n01(rng), sigma.y() * n01(rng), sigma.z() * n01(rng));
    if (!filter.initialised()) {
      filter.initialise(z, R);
    } else {
      filter.predict(dt);
      filter.update(z, R);
    }
    preds.push_back(filter.predict_position(horizon));
    if (k < burn_in) continue;
    s.measurement_rms_m += (z - truth.back()).squaredNorm();
    s.position_rms_m += (filter.position() - truth.back()).squaredNorm();
    s.velocity_rms_mps += (filter.velocity() - vel.back()).squaredNorm();
    ++n;
    if (k - horizon_frames >= burn_in) {
      s.prediction_rms_m += (preds[k - horizon_frames] - truth.back()).squaredNorm();
      ++np;
    }
  }
  s.measurement_rms_m = std::sqrt(s.measurement_rms_m / n);
  s.position_rms_m = std::sqrt(s.position_rms_m / n);
  s.velocity_rms_mps = std::sqrt(s.velocity_rms_mps / n);
  s.prediction_rms_m = std::sqrt(s.prediction_rms_m / np);
  return s;
}

Scores average(const BallFilterOptions& o, double speed) {
  Scores a;
  constexpr int kSeeds = 8;
  for (int i = 0; i < kSeeds; ++i) {
    const Scores s = run(o, 100 + i, speed);
    a.measurement_rms_m += s.measurement_rms_m / kSeeds;
    a.position_rms_m += s.position_rms_m / kSeeds;
    a.velocity_rms_mps += s.velocity_rms_mps / kSeeds;
    a.prediction_rms_m += s.prediction_rms_m / kSeeds;
  }
  return a;
}

TEST(BallFilter, ConstantVelocityVersusConstantAcceleration) {
  BallFilterOptions cv;  // the default
  BallFilterOptions ca;
  ca.model = MotionModel::constant_acceleration;
  // Swept at 0.5 m/s (8 seeds): CV q = 0.1/0.3/1/3 m²/s³ → 0.2 s prediction RMS 49/49/50/53 mm;
  // CA q = 1/3/10/40 m²/s⁵ → 71/70/71/76 mm. CA's extra state buys nothing on this motion; CV with
  // q = 1 (a little above its optimum, so the gate tolerates bounces) is the default.
  ca.process_noise = 10.0;
  for (double speed : {0.3, 0.8}) {
    const Scores a = average(cv, speed), b = average(ca, speed);
    std::printf(
        "speed %.1f m/s: meas %.2f mm | CV pos %.2f mm vel %.1f mm/s pred(0.2 s) %.1f mm | "
        "CA pos %.2f mm vel %.1f mm/s pred %.1f mm\n",
        speed, 1e3 * a.measurement_rms_m, 1e3 * a.position_rms_m, 1e3 * a.velocity_rms_mps,
        1e3 * a.prediction_rms_m, 1e3 * b.position_rms_m, 1e3 * b.velocity_rms_mps,
        1e3 * b.prediction_rms_m);
    // Filtering helps over the raw measurement, and the default model predicts no worse than CA.
    EXPECT_LT(a.position_rms_m, a.measurement_rms_m);
    EXPECT_LT(a.velocity_rms_mps, 0.25);
    EXPECT_LE(a.prediction_rms_m, 1.05 * b.prediction_rms_m);
  }
}

TEST(BallFilter, GateRejectsAFarMeasurementAndAcceptsANearOne) {
  BallFilter f;
  const Eigen::Matrix3d R = 1e-6 * Eigen::Matrix3d::Identity();
  f.initialise({0, 0, 2}, R);
  for (int k = 1; k <= 10; ++k) {
    f.predict(1.0 / 30);
    f.update({0.01 * k, 0, 2}, R);  // 0.3 m/s along x
  }
  f.predict(1.0 / 30);
  EXPECT_TRUE(f.gate({0.11, 0, 2}, R));
  EXPECT_FALSE(f.gate({0.40, 0, 2}, R));  // a second red object 0.3 m away
  EXPECT_NEAR(f.velocity().x(), 0.3, 0.05);
  EXPECT_NEAR(f.predict_position(0.1).x(), 0.11 + 0.03, 0.01);
}

TEST(BallFilter, TransformFrameFollowsAMovingCameraAndRoundTrips) {
  // A ball moving at 0.3 m/s along x seen by a camera that turns by 0.2 rad between frames: after
  // transform_frame the state is the same ball in the new camera's coordinates.
  BallFilter f;
  const Eigen::Matrix3d R = 1e-6 * Eigen::Matrix3d::Identity();
  f.initialise({0.1, 0.0, 2.0}, R);
  for (int k = 1; k <= 10; ++k) {
    f.predict(1.0 / 30);
    f.update({0.1 + 0.01 * k, 0, 2}, R);
  }
  const Eigen::Vector3d p0 = f.position(), v0 = f.velocity();
  const Eigen::Matrix3d P0 = f.position_covariance();
  Eigen::Isometry3d T_new_old = Eigen::Isometry3d::Identity();
  T_new_old.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T_new_old.translation() = Eigen::Vector3d(0.01, -0.02, 0.03);
  f.transform_frame(T_new_old);
  EXPECT_LT((f.position() - T_new_old * p0).norm(), 1e-12);
  EXPECT_LT((f.velocity() - T_new_old.linear() * v0).norm(), 1e-12);
  EXPECT_NEAR(f.position_covariance().trace(), P0.trace(), 1e-15);  // rotation keeps the trace
  BallFilter back = f;
  back.transform_frame(T_new_old.inverse());
  EXPECT_LT((back.position() - p0).norm(), 1e-12);
  EXPECT_LT((back.position_covariance() - P0).norm(), 1e-15);
  // The next measurement of the same ball, in the new frame, passes the gate; the untransformed
  // track would reject it (the camera's turn moved the ball by ≈ 0.4 m in camera coordinates).
  f.predict(1.0 / 30);
  const Eigen::Vector3d z_new = T_new_old * Eigen::Vector3d(0.1 + 0.01 * 11, 0, 2);
  EXPECT_TRUE(f.gate(z_new, R));
  BallFilter naive;
  naive.initialise(p0, P0);
  EXPECT_FALSE(naive.gate(z_new, R));
}

TEST(BallFilter, ManoeuvreGateAcceptsABounceAndStillRejectsASecondObject) {
  BallFilterOptions o;
  o.manoeuvre_velocity_sigma_mps = 1.0;
  BallFilter f(o);
  const Eigen::Matrix3d R = 1e-6 * Eigen::Matrix3d::Identity();
  const double dt = 1.0 / 30;
  f.initialise({0, 0, 2}, R);
  for (int k = 1; k <= 30; ++k) {
    f.predict(dt);
    f.update({0.5 * dt * k, 0, 2}, R);  // 0.5 m/s along x for 1 s
  }
  // Bounce just after the last fix: the ball comes back at 0.5 m/s, 33 mm from the prediction.
  f.predict(dt);
  const Eigen::Vector3d z_bounce(0.5 - 0.5 * dt, 0, 2);
  EXPECT_FALSE(f.gate(z_bounce, R));  // the plain gate drops it …
  EXPECT_TRUE(f.manoeuvre_gate(z_bounce, R, dt));
  EXPECT_FALSE(f.manoeuvre_gate({0.5 + 0.3, 0, 2}, R, dt));  // … a red object 0.3 m away stays out
  EXPECT_FALSE(f.gate_or_manoeuvre({0.5 + 0.3, 0, 2}, R, dt));
  ASSERT_TRUE(f.gate_or_manoeuvre(z_bounce, R, dt));
  f.update(z_bounce, R);
  // With the velocity re-opened the track turns within a few frames.
  for (int k = 2; k <= 4; ++k) {
    f.predict(dt);
    const Eigen::Vector3d z(0.5 - 0.5 * dt * k, 0, 2);
    ASSERT_TRUE(f.gate_or_manoeuvre(z, R, dt)) << k;
    f.update(z, R);
  }
  EXPECT_NEAR(f.velocity().x(), -0.5, 0.1);
  // Plain options: no manoeuvre.
  BallFilter plain;
  plain.initialise({0, 0, 2}, R);
  EXPECT_FALSE(plain.manoeuvre_gate({0.05, 0, 2}, R, dt));
}

TEST(BallFilter, ReflectMirrorsPositionAndVelocity) {
  BallFilter f;
  const Eigen::Matrix3d R = 1e-6 * Eigen::Matrix3d::Identity();
  f.initialise({0.9, 0.1, 0.74}, R);
  for (int k = 1; k <= 10; ++k) {
    f.predict(1.0 / 30);
    f.update({0.9 + 0.01 * k, 0.1 - 0.005 * k, 0.74}, R);
  }
  const Eigen::Vector3d p = f.position(), v = f.velocity();
  const Eigen::Matrix3d P = f.position_covariance();
  f.reflect(0, 0.95);
  EXPECT_NEAR(f.position().x(), 2 * 0.95 - p.x(), 1e-12);
  EXPECT_NEAR(f.position().y(), p.y(), 1e-12);
  EXPECT_NEAR(f.velocity().x(), -v.x(), 1e-12);
  EXPECT_NEAR(f.velocity().y(), v.y(), 1e-12);
  EXPECT_NEAR(f.position_covariance().trace(), P.trace(), 1e-15);
  f.reflect(0, 0.95);  // twice: back where it was
  EXPECT_LT((f.position() - p).norm(), 1e-12);
  EXPECT_LT((f.velocity() - v).norm(), 1e-12);
}

}  // namespace
}  // namespace stereoguide::ball::testing
