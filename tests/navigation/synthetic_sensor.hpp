#pragma once
// A synthetic stair sensor for controller tests: the stair baseline's true end points seen from the
// walker's TRUE (swayed) camera pose, their viewing rays perturbed by angular noise, intersected
// with the floor plane the controller passes in (its nominal belief) — the floor-constraint
// measurement's error model without rendering. Visibility: both end points inside a pinhole field
// of view. Options inject outliers and blind spells (fault tests).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "stereoguide/navigation/stair_approach.hpp"
#include "stereoguide/sim/walker.hpp"

namespace stereoguide::testing {

struct SyntheticStairTruth {
  Eigen::Isometry3d T_world_stair = Eigen::Isometry3d::Identity();  // sim::Staircase convention
  double width_m = 0.8;
  double rise_m = 0.1;
};

struct SyntheticSensorOptions {
  double ray_sigma_rad = 0.0008;  // ≈ 0.4 px at f = 500 px
  double half_fov_x_rad = 0.57;   // ≈ 32.6°: 640 px at f = 500 px
  double half_fov_y_rad = 0.45;   // ≈ 25.6°
  double outlier_probability = 0.0;
  double outlier_offset_m = 0.8;
  int blind_after_calls = -1;  // from this call on, never sees the stair (−1: never blind)
  int hidden_from_call = -1;   // calls hidden_from_call .. + hidden_calls − 1 see nothing
  int hidden_calls = 0;        // (the stair briefly out of view; −1: never)
  // Like the rendered detector, nothing is found when the camera's foot point is closer than this
  // to the baseline (floor distance, perpendicular to it).
  double min_distance_m = 0.0;
  std::uint64_t seed = 1;
};

class SyntheticStairSensor {
 public:
  SyntheticStairSensor(const sim::SimWalker& walker, const SyntheticStairTruth& truth,
                       const SyntheticSensorOptions& o)
      : walker_(walker), truth_(truth), options_(o), rng_(o.seed) {}

  std::optional<navigation::StairMeasurement> operator()(const navigation::FloorInCamera& floor) {
    ++calls_;
    if (options_.blind_after_calls >= 0 && calls_ > options_.blind_after_calls) return std::nullopt;
    if (options_.hidden_from_call >= 0 && calls_ > options_.hidden_from_call &&
        calls_ <= options_.hidden_from_call + options_.hidden_calls) {
      return std::nullopt;
    }
    const Eigen::Isometry3d T_world_camera = walker_.T_world_camera_true();
    const Eigen::Vector3d camera_stair =
        truth_.T_world_stair.inverse() * T_world_camera.translation();
    const double distance_m = -camera_stair.x();  // the stair's x axis is its normal, up the stair
    closest_m_ = std::min(closest_m_, distance_m);
    if (distance_m < options_.min_distance_m) return std::nullopt;
    const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
    navigation::StairMeasurement m;
    std::normal_distribution<double> n(0.0, options_.ray_sigma_rad);
    Eigen::Vector3d ends[2];
    for (int i = 0; i < 2; ++i) {
      const double y = (i == 0 ? 0.5 : -0.5) * truth_.width_m;
      const Eigen::Vector3d p_cam =
          T_camera_world * (truth_.T_world_stair * Eigen::Vector3d(0, y, 0));
      if (p_cam.z() <= 0 || std::abs(p_cam.x() / p_cam.z()) > std::tan(options_.half_fov_x_rad) ||
          std::abs(p_cam.y() / p_cam.z()) > std::tan(options_.half_fov_y_rad)) {
        return std::nullopt;
      }
      const Eigen::Vector3d ray(p_cam.x() / p_cam.z() + n(rng_), p_cam.y() / p_cam.z() + n(rng_),
                                1.0);
      const double denom = floor.normal_left.dot(ray);
      if (denom >= 0) return std::nullopt;  // ray does not hit the believed floor
      ends[i] = ray * (-floor.d_m / denom);
    }
    std::uniform_real_distribution<double> u(0, 1);
    if (u(rng_) < options_.outlier_probability) {
      const Eigen::Vector3d shift = floor.normal_left.unitOrthogonal() * options_.outlier_offset_m;
      ends[0] += shift;
      ends[1] += shift;
    }
    m.endpoint_a_left = ends[0];
    m.endpoint_b_left = ends[1];
    m.step_height_m = truth_.rise_m;
    return m;
  }

  int calls() const { return calls_; }
  // The closest camera-to-baseline floor distance of any call (not hidden).
  double closest_m() const { return closest_m_; }

 private:
  const sim::SimWalker& walker_;
  SyntheticStairTruth truth_;
  SyntheticSensorOptions options_;
  std::mt19937_64 rng_;
  int calls_ = 0;
  double closest_m_ = 1e9;
};

// Truth of the final pose: toe clearance to the riser minus the target, and heading error.
struct ApproachTruth {
  double clearance_error_m;
  double yaw_error_rad;
  double lateral_offset_m;
};
inline ApproachTruth approach_truth(const sim::SimWalker& walker, const SyntheticStairTruth& truth,
                                    double target_clearance_m) {
  const Eigen::Isometry3d& T_world_body =
      walker.stepped_up() ? walker.T_world_body_before_step_up() : walker.T_world_body_true();
  const Eigen::Vector3d toe_stair =
      truth.T_world_stair.inverse() *
      (T_world_body * Eigen::Vector3d(walker.geometry().toe_forward_m, 0, 0));
  const Eigen::Matrix3d R_stair_body =
      truth.T_world_stair.linear().transpose() * T_world_body.linear();
  return {-toe_stair.x() - target_clearance_m, std::atan2(R_stair_body(1, 0), R_stair_body(0, 0)),
          toe_stair.y()};
}

}  // namespace stereoguide::testing
