#pragma once
// A rendered walk toward the scene's stair (`sim render --walk`): the scene file's camera pose
// moved straight ahead along its heading on the floor, one rendered pair per frame, with the
// frame's truth. Recorded in the EuRoC layout (stream/euroc_recording.hpp), it tests every
// stream path against truth.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "stereoguide/sim/scene_file.hpp"

namespace stereoguide::sim {

struct WalkOptions {
  int frames = 20;      // ≥ 1
  double walk_m = 1.0;  // distance walked from the first frame to the last, ≥ 0
  double fps = 30;      // > 0: frame k at k / fps
};

// Throws Error naming the option when out of range.
void validate_walk_options(const WalkOptions& options);

// The left camera's pose at frame k: T_world_left moved by walk_m · k / (frames − 1) along its
// forward axis (z) projected on the floor (world x-y), so height, pitch and roll stay those of the
// scene file and the ground plane in the camera frame is the same on every frame.
Eigen::Isometry3d walk_pose(const SceneFile& scene_file, const WalkOptions& options, int k);

// One line of truth.jsonl for a rendered frame: frame, t_s, T_world_left, and for the first
// stair its distance_m, yaw_deg, step_height_m (DESIGN.md `stairs` keys) and fully_in_view (every
// baseline and riser-edge end point visible in both images); stair is null without a stair.
nlohmann::json walk_truth_record(const RenderedScene& rendered, int frame, double t_s);

}  // namespace stereoguide::sim
