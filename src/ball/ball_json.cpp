#include "stereoguide/ball/ball_json.hpp"

namespace stereoguide::ball {

namespace {
nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

nlohmann::json ball_frame_json(const BallFrame& f) {
  nlohmann::json j;
  j["frame"] = f.frame;
  j["time_s"] = f.time_s;
  j["found"] = f.found();
  j["status"] = to_string(f.status);
  j["center_left_px"] = nullptr;
  j["position_m"] = nullptr;
  j["filtered_position_m"] = nullptr;
  j["velocity_mps"] = nullptr;
  j["radius_m"] = nullptr;
  if (f.measurement) {
    const auto& m = *f.measurement;
    j["center_left_px"] = {m.center_left_px.x(), m.center_left_px.y()};
    j["silhouette_center_left_px"] = {m.left.center_px.x(), m.left.center_px.y()};
    j["position_m"] = vec(m.sphere.center_left);
    j["radius_m"] = m.sphere.radius_m;
    j["fit_rms_px"] = m.sphere.rms_px;
  }
  if (f.filtered_position_left) j["filtered_position_m"] = vec(*f.filtered_position_left);
  // A track's first fix has no velocity estimate yet (the filter's zero prior): null, not [0, 0,
  // 0].
  if (f.velocity_left_mps && !f.track_started) j["velocity_mps"] = vec(*f.velocity_left_mps);
  if (f.predicted_position_left) j["predicted_position_m"] = vec(*f.predicted_position_left);
  return j;
}

}  // namespace stereoguide::ball
