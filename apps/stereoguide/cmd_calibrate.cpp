// stereoguide calibrate: chessboard images → rig file + JSON summary (issue 3; library in calib/).
#include <iostream>

#include "commands.hpp"
#include "stereoguide/calib/stereo_calibration.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::cli {

namespace {

nlohmann::json camera_json(const calib::CameraCalibration& c) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& p : c.parameters) {
    params[p.name] = {{"value", p.value}, {"sigma", p.sigma ? nlohmann::json(*p.sigma) : nlohmann::json(nullptr)},
                      {"estimated", p.sigma.has_value()}};
  }
  return {{"rms_px", c.rms_px}, {"parameters", params}, {"per_view_rms_px", c.per_view_rms_px}};
}

nlohmann::json summary_json(const calib::StereoCalibration& cal, const std::string& rig_path) {
  nlohmann::json views = nlohmann::json::array();
  nlohmann::json flagged = nlohmann::json::array();
  for (const auto& v : cal.views) {
    views.push_back({{"left", v.left_name}, {"right", v.right_name}, {"rms_left_px", v.rms_left_px},
                     {"rms_right_px", v.rms_right_px}, {"rms_px", v.rms_px}, {"outlier", v.outlier}});
    if (v.outlier) flagged.push_back(v.left_name);
  }
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& s : cal.skipped) skipped.push_back({{"left", s.left_name}, {"right", s.right_name}, {"reason", s.reason}});
  const Eigen::Vector3d t = cal.rig.T_right_left.translation();
  return {{"method", cal.method == calib::CalibrationMethod::opencv ? "opencv" : "ekf"},
          {"rig", rig_path},
          {"image_width", cal.rig.left.width},
          {"image_height", cal.rig.left.height},
          {"pairs_used", cal.views.size()},
          {"pairs_skipped", skipped},
          {"rms_left_px", cal.left.rms_px},
          {"rms_right_px", cal.right.rms_px},
          {"rms_stereo_px", cal.rms_stereo_px},
          {"baseline_m", cal.rig.baseline_m()},
          {"T_right_left_translation_m", {t.x(), t.y(), t.z()}},
          {"left", camera_json(cal.left)},
          {"right", camera_json(cal.right)},
          {"per_view", views},
          {"outlier_views", flagged}};
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate", "Calibrate a stereo pair from chessboard images (opencv or the paper's EKF)");
  struct Args {
    std::string board, left, right, out, method = "opencv", json;
    double square_m = 0;
    int ekf_passes = 12;
    bool ekf_tangential = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--board", args->board, "Inner corners COLSxROWS as OpenCV counts them (e.g. 9x6)")->required();
  cmd->add_option("--square", args->square_m, "Square side in metres")->required();
  cmd->add_option("--left", args->left, "Left images (glob, quote it: 'left*.png')")->required();
  cmd->add_option("--right", args->right, "Right images (glob), paired with --left in sorted order")->required();
  cmd->add_option("-o,--output", args->out, "Rig file to write (OpenCV YAML)")->required();
  cmd->add_option("--method", args->method, "opencv (calibrateCamera + stereoCalibrate) or ekf (the paper's filter)")
      ->capture_default_str();
  cmd->add_option("--ekf-passes", args->ekf_passes, "EKF: maximum passes over all points")->capture_default_str();
  cmd->add_flag("--ekf-tangential", args->ekf_tangential,
                "EKF: also estimate p1, p2 (the paper's state holds k1 k2 k5 only)");
  cmd->add_option("--json", args->json, "Write the JSON summary to this file instead of stdout");
  cmd->callback([args] {
    const auto method = calib::parse_calibration_method(args->method);
    const auto board = calib::parse_board(args->board, args->square_m);
    const auto left = calib::expand_image_glob(args->left, "--left");
    const auto right = calib::expand_image_glob(args->right, "--right");
    std::cerr << "detecting " << board.cols << "x" << board.rows << " corners in " << left.size() << " pairs\n";
    const auto corners = calib::detect_stereo_corners(left, right, board);
    for (const auto& s : corners.skipped) std::cerr << "skipped " << s.left_name << " / " << s.right_name << ": " << s.reason << "\n";
    calib::EkfOptions ekf;
    ekf.passes = args->ekf_passes;
    ekf.estimate_tangential = args->ekf_tangential;
    if (ekf.passes < 1) throw Error("must be at least 1", "--ekf-passes");
    const auto cal = calib::calibrate_stereo(corners, board, method, ekf);
    validate_rig(cal.rig, "calibration result");
    write_rig_file(args->out, cal.rig);
    emit_json(summary_json(cal, args->out), args->json);
  });
}

}  // namespace stereoguide::cli
