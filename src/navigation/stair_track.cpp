#include "stereoguide/navigation/stair_track.hpp"

#include <cmath>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::navigation {

const char* to_string(UpdateOutcome outcome) {
  switch (outcome) {
    case UpdateOutcome::initialized:
      return "initialized";
    case UpdateOutcome::accepted:
      return "accepted";
    case UpdateOutcome::gated:
      return "gated";
    case UpdateOutcome::reset:
      return "reset";
  }
  return "unknown";
}

StandingStairTrack::StandingStairTrack(const GroundPlane& ground, const AveragingConfig& averaging,
                                       const GateConfig& gate)
    : camera_height_m_(ground.d_m), filter_(averaging, gate) {
  const Eigen::Vector3d n = ground.normal_left;
  SG_EXPECTS(std::abs(n.norm() - 1) < 1e-6 && ground.d_m > 0);
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - n.z() * n;  // forward, on the floor
  SG_EXPECTS(x.norm() > 1e-6);
  x.normalize();
  Eigen::Matrix3d R_left_floor;
  R_left_floor.col(0) = x;
  R_left_floor.col(1) = n.cross(x);
  R_left_floor.col(2) = n;
  Eigen::Isometry3d T_left_floor = Eigen::Isometry3d::Identity();
  T_left_floor.linear() = R_left_floor;
  T_left_floor.translation() = -ground.d_m * n;
  T_floor_left_ = T_left_floor.inverse();
}

TrackedStair StandingStairTrack::update(const Eigen::Vector3d& a_left,
                                        const Eigen::Vector3d& b_left,
                                        std::optional<double> sigma_distance_m) {
  const Eigen::Vector3d viewpoint(0, 0, camera_height_m_);
  const StairBaseline measured =
      baseline_from_endpoints(to_floor(a_left), to_floor(b_left), viewpoint);
  const double range_m = measured.mid_m.norm();
  TrackedStair out;
  out.outcome = filter_.update(measured, range_m, camera_height_m_, sigma_distance_m);
  const StairBaseline& s = *filter_.estimate_odom();
  out.distance_m = s.mid_m.dot(s.normal());  // the origin's floor distance to the baseline line
  out.yaw_deg = s.normal_yaw_rad / kDeg;
  out.sigma_distance_m = filter_.sigma_position_m();
  out.accepted = filter_.accepted();
  return out;
}

}  // namespace stereoguide::navigation
