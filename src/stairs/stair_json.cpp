#include "stereoguide/stairs/stair_json.hpp"

namespace stereoguide::stairs {

namespace {

nlohmann::json vec(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
nlohmann::json px(const Eigen::Vector2d& q) { return {q.x(), q.y()}; }
nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json estimate_json(const StairEstimate& e, const StairUncertainty& s) {
  return {{"endpoints_m", {vec(e.endpoints_left_m[0]), vec(e.endpoints_left_m[1])}},
          {"distance_m", e.distance_m},
          {"yaw_deg", e.yaw_deg},
          {"step_height_m", opt(e.step_height_m)},
          {"uncertainty",
           {{"distance_m", s.distance_m},
            {"yaw_deg", s.yaw_deg},
            {"step_height_m", opt(s.step_height_m)}}}};
}

}  // namespace

nlohmann::json stair_observation_json(const StairObservation& obs) {
  nlohmann::json j;
  j["found"] = obs.found;
  j["partial"] = obs.partial;
  if (!obs.found) j["reason"] = obs.reason;
  j["warnings"] = obs.warnings;
  const auto& c = obs.combined;
  j["endpoints_m"] = obs.found
                         ? nlohmann::json{vec(c.endpoints_left_m[0]), vec(c.endpoints_left_m[1])}
                         : nlohmann::json(nullptr);
  j["step_height_m"] = obs.found ? opt(c.step_height_m) : nlohmann::json(nullptr);
  j["distance_m"] = obs.found ? nlohmann::json(c.distance_m) : nlohmann::json(nullptr);
  j["yaw_deg"] = obs.found ? nlohmann::json(c.yaw_deg) : nlohmann::json(nullptr);
  j["uncertainty"] = obs.found
                         ? nlohmann::json{{"distance_m", obs.uncertainty.distance_m},
                                          {"yaw_deg", obs.uncertainty.yaw_deg},
                                          {"step_height_m", opt(obs.uncertainty.step_height_m)}}
                         : nlohmann::json(nullptr);
  nlohmann::json methods = nlohmann::json::object();
  methods["floor_constraint"] =
      obs.found && obs.floor_constraint
          ? estimate_json(*obs.floor_constraint, obs.floor_constraint_sigma)
          : nlohmann::json(nullptr);
  methods["triangulation"] = obs.found && obs.triangulation
                                 ? estimate_json(*obs.triangulation, obs.triangulation_sigma)
                                 : nlohmann::json(nullptr);
  j["method_estimates"] = methods;
  nlohmann::json image = nlohmann::json::object();
  if (obs.baseline_px) image["baseline_left_px"] = {px(obs.baseline_px->a), px(obs.baseline_px->b)};
  if (obs.riser_top_px)
    image["riser_top_left_px"] = {px(obs.riser_top_px->a), px(obs.riser_top_px->b)};
  for (int e = 0; e < 2; ++e)
    image["endpoints_right_px"].push_back(obs.endpoints_right_px[e] ? px(*obs.endpoints_right_px[e])
                                                                    : nlohmann::json(nullptr));
  image["hough_lines"] = obs.hough_lines;
  image["epipolar_error_px"] = opt(obs.epipolar_error_px);
  j["image"] = image;
  const auto& t = obs.timing;
  j["timing_ms"] = {{"colour", t.colour_ms}, {"off_plane", t.off_plane_ms},
                    {"edges", t.edges_ms},   {"hough", t.hough_ms},
                    {"lines", t.lines_ms},   {"matching", t.matching_ms},
                    {"total", t.total_ms}};
  return j;
}

}  // namespace stereoguide::stairs
