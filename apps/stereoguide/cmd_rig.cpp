// `stereoguide rig`: validate a rig (any form --rig takes) and print what it says, or write it in
// another tool's format (--export). Thin: the reading, checks and formats are
// stereoguide/camera/rig_file.hpp and rig_formats.hpp.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/rig_formats.hpp"
#include "stereoguide/core/usage_error.hpp"

namespace stereoguide::cli {

namespace {

struct RigOptions {
  std::string rig_path;
  std::string extrinsics_path;
  std::string json_path;
  std::vector<std::string> export_args;  // FORMAT DEST
};

RigFormat export_format(const std::string& name) {
  for (RigFormat f :
       {RigFormat::ros_camera_info, RigFormat::kalibr_camchain, RigFormat::opencv_stereo_calib})
    if (name == to_string(f)) return f;
  throw UsageError("--export: unknown format '" + name + "' (ros DIR, kalibr FILE or opencv DIR)");
}

constexpr double kDegPerRad = 180.0 / M_PI;

nlohmann::json camera_json(const BrownCamera& c) {
  std::vector<double> distortion;
  for (int i = 0; i < static_cast<int>(c.model); ++i)
    distortion.push_back(c.dist[static_cast<size_t>(i)]);
  return {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}, {"distortion", distortion}};
}

nlohmann::json summarise(const StereoRig& rig) {
  nlohmann::json out;
  if (rig.left.width > 0) {
    out["image_size"] = {{"width_px", rig.left.width}, {"height_px", rig.left.height}};
  } else {
    out["image_size"] = nullptr;
  }
  out["left"] = camera_json(rig.left);
  out["right"] = camera_json(rig.right);
  out["baseline_m"] = rig.baseline_m();
  out["optical_axes_angle_deg"] = rig.optical_axes_angle_rad() * kDegPerRad;
  const Eigen::Matrix3d R = rig.T_right_left.linear();
  const Eigen::Vector3d T = rig.T_right_left.translation();
  out["R"] = {
      {R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}};
  out["T_m"] = {T.x(), T.y(), T.z()};
  if (rig.ground) {
    const GroundPlane& g = *rig.ground;
    out["ground_plane"] = {g.normal_left.x(), g.normal_left.y(), g.normal_left.z(), g.d_m};
    out["camera_height_m"] = g.camera_height_m();
    out["pitch_deg"] = g.pitch_down_rad() * kDegPerRad;
    out["roll_deg"] = g.roll_rad() * kDegPerRad;
  } else {
    out["ground_plane"] = nullptr;
  }
  return out;
}

void run_rig(const RigOptions& options) {
  OutputFiles outputs;
  add_rig_input(outputs, options.rig_path);
  if (!options.extrinsics_path.empty()) outputs.add_input(options.extrinsics_path, "--extrinsics");
  Output& json = add_json_output(outputs, options.json_path);
  // The export's outputs are declared (and checked against the inputs) before any reading.
  std::optional<RigFormat> format;
  std::vector<Output*> export_outputs;
  if (!options.export_args.empty()) {
    format = export_format(options.export_args[0]);
    const std::string& dest = options.export_args[1];
    if (*format == RigFormat::kalibr_camchain) {
      export_outputs.push_back(&outputs.add(dest, "--export"));
    } else {
      outputs.add_directory(dest, "--export");
      const char* names[2][2] = {{"left.yaml", "right.yaml"}, {"intrinsics.yml", "extrinsics.yml"}};
      for (const char* name : names[*format == RigFormat::ros_camera_info ? 0 : 1])
        export_outputs.push_back(
            &outputs.add((std::filesystem::path(dest) / name).string(), "--export"));
    }
  }
  const StereoRig rig = options.extrinsics_path.empty()
                            ? load_rig(options.rig_path)
                            : read_opencv_stereo_calib(options.rig_path, options.extrinsics_path);
  if (format) {
    const std::vector<RigExportFile> files = rig_export_files(rig, *format, options.export_args[1]);
    for (std::size_t i = 0; i < files.size(); ++i) export_outputs[i]->write(files[i].text);
  }
  if (rig.left.width <= 0) {
    std::cerr
        << "note: image size unknown (OpenCV stereo_calib files carry none); add image_width and "
           "image_height to "
        << options.rig_path << " or convert to a stereoguide rig file\n";
  }
  nlohmann::json summary = summarise(rig);
  summary["format"] = to_string(locate_rig(options.rig_path).format);
  write_json(json, summary);
  outputs.commit();
}

}  // namespace

void add_rig_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "rig",
      "Validate and summarise a rig (stereoguide, OpenCV stereo_calib, ROS camera_info or Kalibr "
      "form), or export it to another form");
  auto options = std::make_shared<RigOptions>();
  cmd->add_option(
         "--rig", options->rig_path,
         "Rig: a rig file (docs/rig-file.md); OpenCV stereo_calib's intrinsics.yml (its "
         "extrinsics.yml is found beside it), intrinsics.yml,extrinsics.yml or their folder; a "
         "ROS camera_info pair left.yaml,right.yaml or their folder; a Kalibr camchain. The "
         "format is detected from the content")
      ->required();
  cmd->add_option(
      "--extrinsics", options->extrinsics_path,
      "OpenCV stereo_calib's extrinsics.yml (R T ...) when --rig is its intrinsics.yml and the "
      "two are not side by side");
  cmd->add_option("--json", options->json_path,
                  "Write the JSON summary to this file instead of stdout");
  cmd->add_option("--export", options->export_args,
                  "Also write the rig in another tool's format: `ros DIR` (DIR/left.yaml and "
                  "DIR/right.yaml, ROS camera_info), `kalibr FILE` (a Kalibr camchain) or "
                  "`opencv DIR` (DIR/intrinsics.yml and DIR/extrinsics.yml, OpenCV stereo_calib)")
      ->expected(2)
      ->type_name("FORMAT DEST");
  cmd->footer(
      "Inputs: a rig file with image_width, image_height (pixels), M1 D1 M2 D2 (camera matrices in "
      "pixels,\n"
      "distortion in OpenCV order k1 k2 p1 p2 k3 [k4 k5 k6]), R T (X_right = R X_left + T, T in "
      "metres)\n"
      "and optionally ground_plane [nx ny nz d] (left camera frame, n toward the camera, d in "
      "metres).\n"
      "Every check (missing key, matrix shape, non-finite value, R a rotation, non-zero baseline,\n"
      "positive focal length, unit ground normal) reports `error: <what> (<file>:<key>)`, exit 1.\n"
      "\n"
      "Output (JSON): image_size {width_px, height_px} (null when unknown: stereo_calib writes "
      "none),\n"
      "left/right {fx, fy, cx, cy (pixels), distortion (OpenCV order)}, baseline_m, "
      "optical_axes_angle_deg,\n"
      "R, T_m, ground_plane (or null) and, when it is present, camera_height_m (left camera above "
      "the\n"
      "floor), pitch_deg (optical axis below the horizontal, positive looking down) and roll_deg "
      "(about\n"
      "the optical axis, positive when the image x axis turns toward image y); see "
      "docs/rig-file.md.");
  cmd->callback([options] { run_rig(*options); });
}

}  // namespace stereoguide::cli
