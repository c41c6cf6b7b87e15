#include "stereoguide/calib/calibration_json.hpp"

namespace stereoguide::calib {

namespace {

nlohmann::json camera_json(const CameraCalibration& c) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& p : c.parameters) {
    params[p.name] = {{"value", p.value},
                      {"sigma", p.sigma ? nlohmann::json(*p.sigma) : nlohmann::json(nullptr)},
                      {"estimated", p.sigma.has_value()}};
  }
  return {{"rms_px", c.rms_px}, {"parameters", params}, {"per_view_rms_px", c.per_view_rms_px}};
}

// 1σ of R (small rotation about the right camera's axes, degrees), T and the baseline (metres),
// intrinsics held fixed; {"unavailable": reason} when the corners do not determine them.
nlohmann::json extrinsics_sigma_json(const StereoCalibration& cal) {
  if (!cal.extrinsics_sigma) return {{"unavailable", cal.extrinsics_sigma_failure}};
  const ExtrinsicsUncertainty& u = *cal.extrinsics_sigma;
  return {{"R_deg", {u.sigma_rotation_deg.x(), u.sigma_rotation_deg.y(), u.sigma_rotation_deg.z()}},
          {"T_m", {u.sigma_T_m.x(), u.sigma_T_m.y(), u.sigma_T_m.z()}},
          {"baseline_m", u.sigma_baseline_m},
          {"intrinsics", "held fixed"}};
}

}  // namespace

nlohmann::json calibration_json(const StereoCalibration& cal, const std::string& rig_path) {
  nlohmann::json views = nlohmann::json::array();
  nlohmann::json flagged = nlohmann::json::array();
  for (const auto& v : cal.views) {
    views.push_back({{"left", v.left_name},
                     {"right", v.right_name},
                     {"rms_left_px", v.rms_left_px},
                     {"rms_right_px", v.rms_right_px},
                     {"rms_px", v.rms_px},
                     {"outlier", v.outlier}});
    if (v.outlier) flagged.push_back(v.left_name);
  }
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& s : cal.skipped)
    skipped.push_back({{"left", s.left_name}, {"right", s.right_name}, {"reason", s.reason}});
  const Eigen::Vector3d t = cal.rig.T_right_left.translation();
  nlohmann::json out = {
      {"method", cal.method == CalibrationMethod::opencv ? "opencv" : "ekf"},
      {"rig", rig_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(rig_path)},
      {"image_width", cal.rig.left.width},
      {"image_height", cal.rig.left.height},
      {"pairs_used", cal.views.size()},
      {"pairs_skipped", skipped},
      {"rms_left_px", cal.left.rms_px},
      {"rms_right_px", cal.right.rms_px},
      {"rms_stereo_px", cal.rms_stereo_px},
      {"baseline_m", cal.rig.baseline_m()},
      {"T_right_left_translation_m", {t.x(), t.y(), t.z()}},
      {"extrinsics_sigma", extrinsics_sigma_json(cal)},
      {"left", camera_json(cal.left)},
      {"right", camera_json(cal.right)},
      {"per_view", views},
      {"outlier_views", flagged}};
  if (cal.method == CalibrationMethod::ekf) {
    out["ekf_passes"] = cal.ekf_passes;
    out["ekf_converged"] = cal.ekf_converged;
  }
  return out;
}

}  // namespace stereoguide::calib
