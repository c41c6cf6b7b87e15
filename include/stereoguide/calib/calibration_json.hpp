#pragma once
// The stereo calibration as the JSON object `stereoguide calibrate` prints: one function, so the
// CLI and the Python binding's Calibration.to_dict() give the same keys and values.
#include <nlohmann/json.hpp>
#include <string>

#include "stereoguide/calib/stereo_calibration.hpp"

namespace stereoguide::calib {

// Keys: method, rig (rig_path, null when empty), image_width, image_height, pairs_used,
// pairs_skipped, rms_left_px, rms_right_px, rms_stereo_px, baseline_m, T_right_left_translation_m,
// extrinsics_sigma, left, right, per_view, outlier_views; with the ekf method also ekf_passes and
// ekf_converged.
nlohmann::json calibration_json(const StereoCalibration& calibration, const std::string& rig_path);

}  // namespace stereoguide::calib
