#pragma once
// One ball-tracker frame as the JSON Lines record `stereoguide ball` prints (DESIGN.md "Command
// line"): one function, so the CLI and the Python binding's to_dict() give the same keys.
#include <nlohmann/json.hpp>

#include "stereoguide/ball/stereo_ball_tracker.hpp"

namespace stereoguide::ball {

// Keys: frame, time_s, found, status, center_left_px, position_m (this frame's stereo measurement,
// left camera frame), filtered_position_m and velocity_mps (the Kalman filter after this frame;
// velocity null on a track's first frame), radius_m; with a measurement also
// silhouette_center_left_px and fit_rms_px; predicted_position_m when the filter coasts. Without a
// ball every measured field is null (never an invented position).
nlohmann::json ball_frame_json(const BallFrame& frame);

}  // namespace stereoguide::ball
