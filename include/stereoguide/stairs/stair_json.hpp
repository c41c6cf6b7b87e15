#pragma once
// The stair observation as the JSON object `stereoguide stairs` prints (DESIGN.md "Command line"):
// one function, so the CLI and the Python binding's to_dict() give the same keys and values.
#include <nlohmann/json.hpp>

#include "stereoguide/stairs/stair_detector.hpp"

namespace stereoguide::stairs {

// Keys: found, partial, reason (only when not found), endpoints_m, step_height_m, distance_m,
// yaw_deg, uncertainty, method_estimates, image, timing_ms. Measured values are null when not
// found.
nlohmann::json stair_observation_json(const StairObservation& observation);

}  // namespace stereoguide::stairs
