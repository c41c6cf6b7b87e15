#pragma once
// One stair estimate kept over a stream (`stairs --track`) for a standing head: each frame's
// baseline end points (left camera frame) are put in the floor frame under the left camera and
// fused with the step-wise averaging of StairFilter (METHODS A6, stair_estimate.hpp). Without
// odometry the floor frame is the camera's own, so the estimate is valid only while the head
// stands still (a walking head needs odometry to carry the estimate between frames).
//
// Floor frame F (docs/conventions.md): origin the floor point under the left camera
// (p0 = −d·n for the ground plane n·X + d = 0), z = n (up), x = the camera's forward axis
// projected on the floor, y = z × x (left). Distance and yaw as the `stairs` keys: the floor
// distance from the origin to the baseline along its normal, and the normal's yaw
// counter-clockwise seen from above.
#include <Eigen/Geometry>
#include <optional>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/navigation/stair_estimate.hpp"

namespace stereoguide::navigation {

// "initialized", "accepted", "gated", "reset" (the JSON of `stairs --track`).
const char* to_string(UpdateOutcome outcome);

struct TrackedStair {
  double distance_m = 0;
  double yaw_deg = 0;
  std::optional<double> sigma_distance_m;  // 1σ of the filtered midpoint (variance_weighted)
  UpdateOutcome outcome{};
  int accepted = 0;  // measurements fused since (re)initialisation
};

class StandingStairTrack {
 public:
  // Precondition: |ground.normal_left| = 1, the camera above the floor (d > 0) and not looking
  // straight down.
  explicit StandingStairTrack(const GroundPlane& ground, const AveragingConfig& averaging = {},
                              const GateConfig& gate = {});

  // Fuses one measurement (baseline end points in the left camera frame, 1σ of the distance when
  // known) and returns the filtered stair.
  TrackedStair update(const Eigen::Vector3d& a_left, const Eigen::Vector3d& b_left,
                      std::optional<double> sigma_distance_m = std::nullopt);

  // A point of the left camera frame in F.
  Eigen::Vector3d to_floor(const Eigen::Vector3d& p_left) const { return T_floor_left_ * p_left; }

 private:
  Eigen::Isometry3d T_floor_left_;
  double camera_height_m_;
  StairFilter filter_;
};

}  // namespace stereoguide::navigation
