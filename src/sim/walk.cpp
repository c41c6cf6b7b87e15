#include "stereoguide/sim/walk.hpp"

#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::sim {

void validate_walk_options(const WalkOptions& o) {
  if (!(o.frames >= 1 && o.frames <= 100000))
    throw Error("the walk needs 1 to 100000 frames", "--frames");
  if (!(std::isfinite(o.walk_m) && o.walk_m >= 0 && o.walk_m <= 100))
    throw Error("the walk length must be in [0, 100] m", "--walk-m");
  if (!(std::isfinite(o.fps) && o.fps > 0 && o.fps <= 10000))
    throw Error("the frame rate must be in (0, 10000] Hz", "--fps");
}

Eigen::Isometry3d walk_pose(const SceneFile& sf, const WalkOptions& o, int k) {
  SG_EXPECTS(k >= 0 && k < o.frames);
  Eigen::Vector3d forward = sf.T_world_left.linear().col(2);
  forward.z() = 0;
  // A camera looking straight down has no heading: it stands still.
  if (forward.norm() < 1e-9) return sf.T_world_left;
  const double travelled = o.frames > 1 ? o.walk_m * k / (o.frames - 1) : 0.0;
  Eigen::Isometry3d T = sf.T_world_left;
  T.translation() += travelled * forward.normalized();
  return T;
}

nlohmann::json walk_truth_record(const RenderedScene& rendered, int frame, double t_s) {
  nlohmann::json record = {{"frame", frame},
                           {"t_s", t_s},
                           {"T_world_left", rendered.truth.at("T_world_left")},
                           {"stair", nullptr}};
  const auto& stairs = rendered.truth.at("stairs");
  if (stairs.empty()) return record;
  const auto& stair = stairs.at(0);
  const auto visible = [](const nlohmann::json& edge) {
    for (const char* end : {"left_end", "right_end"})
      if (!edge.at(end).at("left_visible").get<bool>() ||
          !edge.at(end).at("right_visible").get<bool>())
        return false;
    return true;
  };
  bool in_view = visible(stair.at("baseline"));
  for (const auto& edge : stair.at("riser_top_edges")) in_view = in_view && visible(edge);
  const auto& m = stair.at("measurement");
  record["stair"] = {{"distance_m", m.at("distance_m")},
                     {"yaw_deg", m.at("yaw_deg")},
                     {"step_height_m", m.at("step_height_m")},
                     {"fully_in_view", in_view}};
  return record;
}

}  // namespace stereoguide::sim
