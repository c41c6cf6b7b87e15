// stereoguide calibrate: chessboard images → rig file + JSON summary (library in calib/).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/calib/calibration_json.hpp"
#include "stereoguide/calib/stereo_calibration.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/results_doc.hpp"
#include "stereoguide/core/usage_error.hpp"

namespace stereoguide::cli {

namespace {

std::string fmt(double v, const char* f = "%.6f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// The `calibration` section of the results doc: both methods on the same corners, side by side,
// with the acceptance checks of docs/calibration.md (ekf's stereo RMS within 2 % of opencv's; every
// intrinsic within 3 σ, σ of both combined: abs(a − b) ≤ 3 √(σa² + σb²); no "|" in cells).
std::string comparison_markdown(const calib::StereoCalibration& cv,
                                const calib::StereoCalibration& ekf, const std::string& command) {
  std::ostringstream md;
  md << "### Stereo calibration, opencv vs ekf on the same corners\n\n`" << command << "`\n\n"
     << cv.views.size() << " pairs used, " << cv.skipped.size() << " skipped.\n\n"
     << "| | opencv (calibrateCamera + stereoCalibrate) | ekf (docs/methods.md A1) | check "
        "|\n|---|---|---|---|\n";
  const double ratio = ekf.rms_stereo_px / cv.rms_stereo_px;
  md << "| rms left (px) | " << fmt(cv.left.rms_px) << " | " << fmt(ekf.left.rms_px)
     << " | ekf/opencv " << fmt(ekf.left.rms_px / cv.left.rms_px, "%.4f") << " |\n";
  md << "| rms right (px) | " << fmt(cv.right.rms_px) << " | " << fmt(ekf.right.rms_px)
     << " | ekf/opencv " << fmt(ekf.right.rms_px / cv.right.rms_px, "%.4f") << " |\n";
  md << "| rms stereo (px) | " << fmt(cv.rms_stereo_px) << " | " << fmt(ekf.rms_stereo_px)
     << " | ekf/opencv " << fmt(ratio, "%.4f")
     << (ratio <= 1.02 ? " ≤ 1.02: **pass**" : " > 1.02: **FAIL**") << " |\n";
  md << "| baseline (m) | " << fmt(cv.rig.baseline_m()) << " | " << fmt(ekf.rig.baseline_m())
     << " | " << fmt(100 * (ekf.rig.baseline_m() / cv.rig.baseline_m() - 1), "%+.3f") << " % |\n";
  int within = 0, compared = 0;
  for (int c = 0; c < 2; ++c) {
    const auto& a = c == 0 ? cv.left : cv.right;
    const auto& b = c == 0 ? ekf.left : ekf.right;
    for (std::size_t i = 0; i < a.parameters.size() && i < b.parameters.size(); ++i) {
      const auto& pa = a.parameters[i];
      const auto& pb = b.parameters[i];
      auto cell = [](const calib::ParameterEstimate& p) {
        std::string text = fmt(p.value, "%.5f");
        if (p.sigma) {
          text += " ± ";
          text += fmt(*p.sigma, "%.5f");
        } else {
          text += " (fixed)";
        }
        return text;
      };
      std::string check = "not estimated by both";
      if (pa.sigma && pb.sigma) {
        const double z = std::abs(pa.value - pb.value) /
                         std::sqrt(*pa.sigma * *pa.sigma + *pb.sigma * *pb.sigma);
        ++compared;
        within += z <= 3.0 ? 1 : 0;
        check = "abs(Δ)/σ ";
        check += fmt(z, "%.2f");
        check += z <= 3.0 ? " ≤ 3: **pass**" : " > 3: **FAIL**";
      }
      md << "| " << (c == 0 ? "left " : "right ") << pa.name << " | " << cell(pa) << " | "
         << cell(pb) << " | " << check << " |\n";
    }
  }
  md << "\n"
     << within << " of " << compared
     << " intrinsics estimated by both within 3 σ; EKF passes run: " << ekf.ekf_passes
     << ". σ: OpenCV's stdDeviationsIntrinsics, the EKF's final covariance.\n";
  return md.str();
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "calibrate", "Calibrate a stereo pair from chessboard images (opencv or the paper's EKF)");
  struct Args {
    std::string board, left, right, out, method = "opencv", json, results_doc,
                                         subpix_window = "adaptive";
    double square_m = 0;
    int ekf_passes = 100;
    bool ekf_tangential = false;
    bool allow_unusual_scale = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--board", args->board,
                  "Inner corners COLSxROWS as OpenCV counts them (e.g. 9x6)")
      ->required();
  cmd->add_option("--square", args->square_m,
                  "Square side in metres (1 mm to 0.5 m unless --allow-unusual-scale; at most 10)")
      ->required()
      ->check(number_in_range(1e-6, 10));
  cmd->add_flag("--allow-unusual-scale", args->allow_unusual_scale,
                "Accept a square outside 1 mm to 0.5 m and a calibrated baseline outside 5 mm to "
                "5 m (a square given in millimetres by mistake makes the baseline 1000x too long)");
  cmd->add_option("--left", args->left, "Left images (glob, quote it: 'left*.png')")->required();
  cmd->add_option("--right", args->right, "Right images (glob), paired with --left in sorted order")
      ->required();
  cmd->add_option("-o,--output", args->out, "Rig file to write (OpenCV YAML)")->required();
  cmd->add_option("--method", args->method,
                  "opencv (calibrateCamera + stereoCalibrate) or ekf (the paper's filter)")
      ->capture_default_str();
  cmd->add_option(
         "--subpix-window", args->subpix_window,
         "cornerSubPix window: adaptive (half-window 11, shrunk so it never reaches a neighbouring "
         "corner: "
         "small or distant boards) or fixed (half-window 11 always, as OpenCV's stereo_calib; "
         "biased where "
         "corners are < 24 px apart: 1 % focal, 3 % baseline error on rendered 25 px squares)")
      ->capture_default_str();
  cmd->add_option("--ekf-passes", args->ekf_passes,
                  "EKF: maximum passes over all points (it stops earlier once the RMS settles)")
      ->capture_default_str();
  cmd->add_flag("--ekf-tangential", args->ekf_tangential,
                "EKF: also estimate p1, p2 (the paper's state holds k1 k2 k5 only)");
  cmd->add_option("--json", args->json, "Write the JSON summary to this file instead of stdout");
  cmd->add_option(
      "--results-doc", args->results_doc,
      "Also calibrate with the other method on the same corners and write both side by side, with "
      "the acceptance checks of docs/calibration.md (ekf RMS within 2 %, intrinsics within 3 "
      "sigma), into the `calibration` section of this markdown file");
  cmd->callback([args] {
    // Every argument and output path is checked before the (slow) detection, so a typo fails in a
    // second and never after the rig file was written.
    const auto method = calib::parse_calibration_method(args->method);
    const auto board = calib::parse_board(args->board, args->square_m);
    if (!args->allow_unusual_scale && !(args->square_m >= 1e-3 && args->square_m <= 0.5))
      throw UsageError("a " + fmt(args->square_m, "%g") +
                           " m square is outside 1 mm to 0.5 m (millimetres by mistake? the size "
                           "is in metres); --allow-unusual-scale to calibrate with it anyway",
                       "--square");
    const auto window = calib::parse_subpix_window(args->subpix_window);
    calib::EkfOptions ekf;
    ekf.passes = args->ekf_passes;
    ekf.estimate_tangential = args->ekf_tangential;
    if (ekf.passes < 1) throw Error("must be at least 1", "--ekf-passes");
    OutputFiles outputs;
    Output& rig_out = outputs.add(args->out, "-o");
    Output& json = add_json_output(outputs, args->json);
    if (!args->results_doc.empty()) classify_output_path(args->results_doc, "--results-doc");
    const auto left = calib::expand_image_glob(args->left, "--left");
    const auto right = calib::expand_image_glob(args->right, "--right");
    for (const auto& p : left) outputs.add_input(p, "--left");
    for (const auto& p : right) outputs.add_input(p, "--right");
    for (size_t i = 0; i < left.size() && i < right.size(); ++i)
      if (std::error_code ec; std::filesystem::equivalent(left[i], right[i], ec))
        throw Error("--left and --right name the same image " + left[i].string(), "--left/--right");
    std::cerr << "detecting " << board.cols << "x" << board.rows << " corners in " << left.size()
              << " pairs\n";
    const auto corners = calib::detect_stereo_corners(left, right, board, 3, window);
    for (const auto& s : corners.skipped)
      std::cerr << "skipped " << s.left_name << " / " << s.right_name << ": " << s.reason << "\n";
    const auto cal = calib::calibrate_stereo(corners, board, method, ekf);
    if (const auto why = calib::stereo_inconsistency(cal)) throw Error(*why, "--left/--right");
    if (const double b = cal.rig.baseline_m(); !args->allow_unusual_scale && !(b >= 5e-3 && b <= 5))
      throw Error("the calibrated baseline " + fmt(b, "%g") +
                      " m is outside 5 mm to 5 m: is --square in metres? (--allow-unusual-scale "
                      "to write the rig anyway)",
                  "--square");
    // The left camera is the reference and X_right = R X_left + T: a side-by-side rig has T_x < 0.
    const Eigen::Vector3d T = cal.rig.T_right_left.translation();
    if (T.x() > 0 && T.x() > std::abs(T.y()) && T.x() > std::abs(T.z()))
      std::cerr << "warning: T_x = " << T.x()
                << " m > 0: the --left camera is to the right of the --right one; "
                   "were --left and --right swapped?\n";
    if (method == calib::CalibrationMethod::ekf && !cal.ekf_converged)
      std::cerr
          << "warning: the EKF had not settled after --ekf-passes " << ekf.passes
          << " (ekf_converged false in the JSON); raise --ekf-passes or use --method opencv\n";
    // Flagged views (JSON `outlier`) are worth a warning only when they are bad in absolute terms
    // too: on rendered sets a 0.11 px view among 0.05 px ones is flagged, and fine (OpenCV's sample
    // set: 0.53 px among 0.3 px).
    for (const auto& v : cal.views)
      if (v.outlier && v.rms_px > 1.0)
        std::cerr << "warning: " << v.left_name << " / " << v.right_name
                  << " fits far worse than the other pairs (rms " << v.rms_px
                  << " px): a mismatched pair, a moved board or a bad detection? If so, remove it "
                     "and rerun\n";
    validate_rig(cal.rig, "calibration result");
    rig_out.write(rig_file_text(cal.rig, rig_out.extension(), args->out));
    if (!args->results_doc.empty()) {
      const auto other_method = method == calib::CalibrationMethod::opencv
                                    ? calib::CalibrationMethod::ekf
                                    : calib::CalibrationMethod::opencv;
      const auto other = calib::calibrate_stereo(corners, board, other_method, ekf);
      const bool cv_first = method == calib::CalibrationMethod::opencv;
      std::string command = "stereoguide calibrate --board ";
      command += args->board;
      command += " --square ";
      command += fmt(args->square_m, "%g");
      command += " --left '";
      command += args->left;
      command += "' --right '";
      command += args->right;
      command += "' -o rig.yaml --method ";
      command += args->method;
      if (args->ekf_tangential) command += " --ekf-tangential";
      if (window == calib::SubpixWindow::fixed) command += " --subpix-window fixed";
      command += " --results-doc ";
      command += args->results_doc;
      update_results_section(
          args->results_doc, "calibration",
          comparison_markdown(cv_first ? cal : other, cv_first ? other : cal, command));
    }
    write_json(json, calib::calibration_json(cal, args->out));
    outputs.commit();
  });
}

}  // namespace stereoguide::cli
