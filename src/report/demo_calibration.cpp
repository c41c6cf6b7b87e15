// Demo stage "calibration": chessboard views rendered through the humanoid head's lens, calibrated
// by OpenCV's recipe and by the paper's EKF (METHODS A1) through `stereoguide calibrate`'s own
// library path, compared with the rig that rendered them.
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "report/demo_stages.hpp"
#include "stereoguide/calib/stereo_calibration.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/progress.hpp"
#include "stereoguide/report/vega_charts.hpp"
#include "stereoguide/sim/default_scenes.hpp"

namespace stereoguide::report {

namespace {

std::string numbered(const char* prefix, int i) {
  char name[32];
  std::snprintf(name, sizeof name, "%s_%02d.png", prefix, i);
  return name;
}

std::string with_sigma(const calib::ParameterEstimate& p, int decimals) {
  std::string s = fixed(p.value, decimals);
  if (p.sigma) {
    s += " ± ";
    s += fixed(*p.sigma, decimals);
  }
  return s;
}

const calib::ParameterEstimate& parameter(const calib::CameraCalibration& c,
                                          const std::string& name) {
  for (const auto& p : c.parameters) {
    if (p.name == name) return p;
  }
  throw Error("calibration result lacks parameter", name);
}

}  // namespace

StageOutput run_calibration_stage(const StageContext& context) {
  const auto dir = context.out_dir / "calibration";
  std::filesystem::create_directories(dir);
  const StereoRig truth = sim::humanoid_head_rig();
  const sim::Chessboard board_model{};
  const int count = 12;
  const auto views = sim::default_chessboard_views(board_model, count);

  std::vector<std::filesystem::path> left_paths, right_paths;
  {
    ProgressBar bar("  rendering chessboard views", count, context.show_progress);
    for (int i = 0; i < count; ++i) {
      const auto& view = views[static_cast<std::size_t>(i)];
      const auto images = sim::render_stereo(view.scene, truth, view.T_world_left,
                                             sim::default_render_options(context.seed + 17 * i));
      left_paths.push_back(dir / numbered("left", i));
      right_paths.push_back(dir / numbered("right", i));
      write_image_atomically(left_paths.back(), images.left);
      write_image_atomically(right_paths.back(), images.right);
      bar.tick();
    }
  }
  const calib::BoardSpec board{
      .cols = board_model.cols, .rows = board_model.rows, .square_m = board_model.square_m};
  // Adaptive refinement window: OpenCV's fixed 11 px one reaches neighbouring corners on these
  // small boards (docs/calibration.md).
  const auto corners = calib::detect_stereo_corners(left_paths, right_paths, board, 3,
                                                    calib::SubpixWindow::adaptive);
  const auto opencv = calib::calibrate_stereo(corners, board, calib::CalibrationMethod::opencv);
  const auto ekf = calib::calibrate_stereo(corners, board, calib::CalibrationMethod::ekf);

  // One view with its detected corners, so a reader sees what the calibration was fed.
  {
    const auto& pair =
        corners.pairs.front();  // skipped pairs are not in `pairs`: read this pair's own file
    cv::Mat view = read_image(pair.left_name);
    cv::drawChessboardCorners(view, {board.cols, board.rows}, pair.q_left, true);
    write_image_atomically(dir / "corners.png", view);
  }

  const BrownCamera& L = truth.left;
  const double truth_values[] = {L.fx, L.fy, L.cx, L.cy, L.dist[0], L.dist[1]};
  const char* names[] = {"fx", "fy", "cx", "cy", "k1", "k2"};
  const int decimals[] = {2, 2, 2, 2, 4, 4};
  Table table;
  table.header = {"left camera", "truth", "opencv", "ekf (paper) ± 1σ"};
  for (int i = 0; i < 6; ++i) {
    table.rows.push_back({names[i], fixed(truth_values[i], decimals[i]),
                          fixed(parameter(opencv.left, names[i]).value, decimals[i]),
                          with_sigma(parameter(ekf.left, names[i]), decimals[i])});
  }
  table.rows.push_back({"baseline mm", fixed(truth.baseline_m() * 1000, 2),
                        fixed(opencv.rig.baseline_m() * 1000, 2),
                        fixed(ekf.rig.baseline_m() * 1000, 2)});
  table.rows.push_back(
      {"RMS left px", "", fixed(opencv.left.rms_px, 3), fixed(ekf.left.rms_px, 3)});
  table.rows.push_back(
      {"RMS stereo px", "", fixed(opencv.rms_stereo_px, 3), fixed(ekf.rms_stereo_px, 3)});
  table.rows.push_back({"pairs used (of " + std::to_string(count) + ")", "",
                        std::to_string(opencv.views.size()), std::to_string(ekf.views.size())});

  std::vector<XYPoint> per_view;
  for (const auto* cal : {&opencv, &ekf}) {
    const char* series = cal->method == calib::CalibrationMethod::opencv ? "opencv" : "ekf (paper)";
    for (std::size_t i = 0; i < cal->views.size(); ++i) {
      per_view.push_back({series, static_cast<double>(i), cal->views[i].rms_px});
    }
  }

  const auto left_glob = shell_path(dir / "left_*.png");
  const auto right_glob = shell_path(dir / "right_*.png");
  std::string calibrate = "stereoguide calibrate --board ";
  calibrate += std::to_string(board.cols);
  calibrate += 'x';
  calibrate += std::to_string(board.rows);
  calibrate += " --square ";
  calibrate += fixed(board.square_m, 3);
  calibrate += " --left ";
  calibrate += left_glob;
  calibrate += " --right ";
  calibrate += right_glob;
  calibrate += " --subpix-window adaptive --method ";

  Panel accuracy;
  accuracy.title = "Calibrated against the rig that rendered the views";
  accuracy.text =
      "Same corners for both methods (findChessboardCorners + cornerSubPix with a window sized to "
      "the squares). The EKF estimates the paper's "
      "state (fx, fy, cx, cy, k1, k2, k3; tangential held at 0), so its k1/k2 absorb the lens's "
      "small "
      "tangential terms; σ comes from the filter covariance.";
  accuracy.chart =
      Chart{xy_chart("Re-projection RMS per view", {"view", "RMS (px)"}, per_view, true)};
  accuracy.table = table;
  accuracy.commands = {calibrate + "opencv -o rig_opencv.yaml", calibrate + "ekf -o rig_ekf.yaml"};

  Panel corners_panel;
  corners_panel.title = "What the calibration was fed";
  corners_panel.text = "One of the rendered views with its detected inner corners.";
  corners_panel.image = Image{"calibration/corners.png", "detected chessboard corners"};

  write_stage_json(dir / "summary.json", {{"views", count},
                                          {"pairs_used", opencv.views.size()},
                                          {"opencv",
                                           {{"fx", opencv.left.camera.fx},
                                            {"rms_stereo_px", opencv.rms_stereo_px},
                                            {"baseline_m", opencv.rig.baseline_m()}}},
                                          {"ekf",
                                           {{"fx", ekf.left.camera.fx},
                                            {"rms_stereo_px", ekf.rms_stereo_px},
                                            {"baseline_m", ekf.rig.baseline_m()}}}});

  const double fx_error = std::abs(ekf.left.camera.fx - L.fx) / L.fx;
  const double baseline_error =
      std::abs(ekf.rig.baseline_m() - truth.baseline_m()) / truth.baseline_m();
  StageOutput out;
  out.section = {
      "calibration",
      "Calibration",
      "Paper A calibrates its cameras with an extended Kalman filter (docs/methods.md A1). Here "
      "both it and "
      "OpenCV's stereoCalibrate run on chessboards rendered through a known lens.",
      {accuracy, corners_panel}};
  std::string measured = "fx ";
  measured += fixed(fx_error * 100, 3);
  measured += " %, baseline ";
  measured += fixed(baseline_error * 100, 3);
  measured += " %, RMS ";
  measured += fixed(ekf.rms_stereo_px, 3);
  measured += " px";
  out.summary_rows.push_back({"EKF calibration (rendered boards)", measured,
                              "fx ≤ 0.3 %, baseline ≤ 0.5 %",
                              verdict(fx_error <= 0.003 && baseline_error <= 0.005)});
  out.headline = "calibration: " + measured;
  return out;
}

}  // namespace stereoguide::report
