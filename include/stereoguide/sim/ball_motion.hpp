#pragma once
// A ball rolling on a horizontal surface (the floor or a table) with random accelerations —
// "unpredictable" motion as in paper A's grasping experiment (METHODS A7). World frame (x forward,
// y left, z up; docs/conventions.md). Deterministic for a seed.
//
// Model: the centre moves in the plane z = surface_z_m + radius_m. Every `change_interval_s` a new
// random horizontal acceleration a ~ N(0, accel_sigma_mps2² I) is drawn; in addition a speed
// regulator k (v_nominal − |v|) v̂ keeps the speed near `speed_mps`; the ball bounces
// (elastically) off the edges of the rectangle [min_xy, max_xy].
#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace stereoguide::sim {

struct BallMotionOptions {
  double radius_m = 0.05;
  double surface_z_m = 0.0;
  Eigen::Vector2d start_xy{2.0, 0.0};
  double heading_rad = 1.5707963267948966;  // initial direction of travel (from +x, CCW)
  double speed_mps = 0.3;
  double accel_sigma_mps2 = 0.5;
  double change_interval_s = 0.2;
  double speed_gain_per_s = 2.0;
  Eigen::Vector2d min_xy{1.0, -1.0};
  Eigen::Vector2d max_xy{3.0, 1.0};
  std::uint64_t seed = 0;
};

class BallMotion {
 public:
  explicit BallMotion(const BallMotionOptions& options);
  // Advances by dt_s (internally in steps of ≤ 1 ms).
  void step(double dt_s);
  double time_s() const { return t_s_; }
  Eigen::Vector3d center_world() const;
  Eigen::Vector3d velocity_world() const { return {v_.x(), v_.y(), 0.0}; }
  Eigen::Vector3d acceleration_world() const { return {a_.x(), a_.y(), 0.0}; }
  const BallMotionOptions& options() const { return options_; }

 private:
  BallMotionOptions options_;
  std::mt19937_64 rng_;
  Eigen::Vector2d p_, v_, a_rand_, a_;
  double t_s_ = 0, next_change_s_ = 0;
};

}  // namespace stereoguide::sim
