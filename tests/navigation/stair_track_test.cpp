// stairs --track for a standing head: measurements in the floor frame under the camera, fused by
// the step-wise averaging; the filtered distance beats the single frames' scatter.
#include "stereoguide/navigation/stair_track.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stereoguide/core/angles.hpp"

namespace stereoguide::navigation {
namespace {

// A head 1.6 m up, pitched down 28°: the up direction in the left camera frame (y down, z ahead)
// is (0, −cos θ, −sin θ); forward on the floor is (0, −sin θ, cos θ); left is −x.
struct PitchedHead {
  double pitch_rad = 28.0 * kDeg, height_m = 1.6;
  GroundPlane ground() const {
    return {.normal_left = {0, -std::cos(pitch_rad), -std::sin(pitch_rad)}, .d_m = height_m};
  }
  Eigen::Vector3d floor_point(double forward_m, double left_m) const {
    const GroundPlane g = ground();
    const Eigen::Vector3d x(0, -std::sin(pitch_rad), std::cos(pitch_rad)), y(-1, 0, 0);
    return -g.d_m * g.normal_left + forward_m * x + left_m * y;
  }
};

TEST(StandingStairTrack, FloorFrameDistanceAndYawMatchTheGeometry) {
  const PitchedHead head;
  StandingStairTrack track(head.ground());
  EXPECT_TRUE(
      track.to_floor(head.floor_point(2.0, 0.3)).isApprox(Eigen::Vector3d(2.0, 0.3, 0), 1e-12));
  // A baseline 2 m ahead turned 10° counter-clockwise (seen from above) about its midpoint.
  const double yaw = 10.0 * kDeg;
  const Eigen::Vector2d along(-std::sin(yaw), std::cos(yaw));  // the baseline's direction
  const Eigen::Vector2d a = Eigen::Vector2d(2.0, 0) + 0.4 * along,
                        b = Eigen::Vector2d(2.0, 0) - 0.4 * along;
  const TrackedStair t =
      track.update(head.floor_point(a.x(), a.y()), head.floor_point(b.x(), b.y()));
  EXPECT_EQ(t.outcome, UpdateOutcome::initialized);
  EXPECT_NEAR(t.distance_m, 2.0 * std::cos(yaw), 1e-9);
  EXPECT_NEAR(t.yaw_deg, 10.0, 1e-9);
}

TEST(StandingStairTrack, FilteredDistanceBeatsSingleFrames) {
  const PitchedHead head;
  StandingStairTrack track(head.ground());
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);  // 1 cm along the floor
  double sum_sq = 0;
  TrackedStair last;
  const int n = 20;
  for (int k = 0; k < n; ++k) {
    const double e = noise(rng);
    sum_sq += e * e;
    last = track.update(head.floor_point(2.0 + e, 0.4), head.floor_point(2.0 + e, -0.4), 0.01);
  }
  const double single_rms = std::sqrt(sum_sq / n);
  EXPECT_EQ(last.accepted, n);
  EXPECT_LT(std::abs(last.distance_m - 2.0), 0.5 * single_rms)
      << last.distance_m << " vs single-frame RMS " << single_rms;
  ASSERT_TRUE(last.sigma_distance_m);
  EXPECT_LT(*last.sigma_distance_m, 0.01);
}

}  // namespace
}  // namespace stereoguide::navigation
