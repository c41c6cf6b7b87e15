// stereoguide ball --rig rig.yaml --left GLOB|VIDEO|INDEX --right GLOB|VIDEO|INDEX
//                  [--json FILE] [--overlay-dir DIR] [--fps F] [--hue-min-deg H --hue-max-deg H ...]
//                  [--color-model hsv|hue-histogram] [--hist-bins N]
// One JSON object per frame (JSON Lines): frame, time_s, found, status, center_left_px,
// position_m (this frame's stereo measurement, left camera frame), filtered_position_m and
// velocity_mps (the Kalman filter after this frame), radius_m; predicted_position_m when the
// filter coasts. Without a ball every measured field is null (never an invented position).
#include <filesystem>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "stereoguide/ball/ball_overlay.hpp"
#include "stereoguide/ball/stereo_ball_tracker.hpp"
#include "stereoguide/ball/video_stereo_source.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::cli {
namespace {

struct BallArgs {
  std::string rig, left, right, json, overlay_dir;
  double fps = 30;
  ball::HsvRange hsv;
  std::string color_model = "hsv";
  int hist_bins = 30;
};

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json frame_json(const ball::BallFrame& f) {
  nlohmann::json j;
  j["frame"] = f.frame;
  j["time_s"] = f.time_s;
  j["found"] = f.found();
  j["status"] = ball::to_string(f.status);
  j["center_left_px"] = nullptr;
  j["position_m"] = nullptr;
  j["filtered_position_m"] = nullptr;
  j["velocity_mps"] = nullptr;
  j["radius_m"] = nullptr;
  if (f.measurement) {
    const auto& m = *f.measurement;
    j["center_left_px"] = {m.center_left_px.x(), m.center_left_px.y()};
    j["silhouette_center_left_px"] = {m.left.center_px.x(), m.left.center_px.y()};
    j["position_m"] = vec(m.sphere.center_left);
    j["radius_m"] = m.sphere.radius_m;
    j["fit_rms_px"] = m.sphere.rms_px;
  }
  if (f.filtered_position_left) j["filtered_position_m"] = vec(*f.filtered_position_left);
  if (f.velocity_left_mps) j["velocity_mps"] = vec(*f.velocity_left_mps);
  if (f.predicted_position_left) j["predicted_position_m"] = vec(*f.predicted_position_left);
  return j;
}

void run_ball(const BallArgs& a) {
  const StereoRig rig = read_rig_file(a.rig);
  ball::BallTrackerOptions options;
  options.color = ball::ColorModel(a.hsv);
  if (a.color_model == "hue-histogram") {
    options.learn_hue_histogram_bins = a.hist_bins;
  } else if (a.color_model != "hsv") {
    throw Error("unknown colour model '" + a.color_model + "' (hsv, hue-histogram)", "--color-model");
  }
  ball::StereoBallTracker tracker(rig, options);
  auto source = ball::open_stereo_source(a.left, a.right, a.fps);
  if (!a.overlay_dir.empty()) std::filesystem::create_directories(a.overlay_dir);
  std::ostringstream lines;  // for --json FILE: written whole at the end, or not at all
  while (auto frame = source->next()) {
    if (frame->left.size() != rig.image_size())
      throw Error("frame size " + std::to_string(frame->left.cols) + "x" + std::to_string(frame->left.rows) +
                      " differs from the rig's " + std::to_string(rig.image_size().width) + "x" +
                      std::to_string(rig.image_size().height),
                  frame->left_name + " (frame " + std::to_string(frame->index) + ")");
    if (frame->left.type() != CV_8UC3) throw Error("expected 8-bit colour images", frame->left_name);
    const ball::BallFrame f = tracker.process(frame->left, frame->right, frame->time_s);
    const std::string line = frame_json(f).dump();
    if (a.json.empty() || a.json == "-") {
      std::cout << line << "\n" << std::flush;
    } else {
      lines << line << "\n";
    }
    if (!a.overlay_dir.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "ball_%06d.png", f.frame);
      write_image_atomically(std::filesystem::path(a.overlay_dir) / name,
                             ball::draw_ball_overlay(frame->left, f, rig, tracker.track_radius_m()));
    }
  }
  if (!a.json.empty() && a.json != "-") write_text_atomically(a.json, lines.str());
}

}  // namespace

void add_ball_command(CLI::App& app) {
  auto args = std::make_shared<BallArgs>();
  auto* cmd = app.add_subcommand("ball", "Track a red ball in stereo: one JSON object per frame (JSON Lines)");
  cmd->add_option("--rig", args->rig, "rig file (OpenCV YAML)")->required();
  cmd->add_option("--left", args->left, "left images (glob, quoted), a video file, or a camera index")->required();
  cmd->add_option("--right", args->right, "right images (glob), a video file, or a camera index")->required();
  cmd->add_option("--json", args->json, "write the JSON Lines to FILE (atomically) instead of stdout");
  cmd->add_option("--overlay-dir", args->overlay_dir, "write annotated left frames ball_NNNNNN.png here");
  cmd->add_option("--fps", args->fps, "frame rate of image sequences (timestamps)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--hue-min-deg", args->hsv.hue_min_deg, "ball hue range start (wraps through 0)")->capture_default_str();
  cmd->add_option("--hue-max-deg", args->hsv.hue_max_deg, "ball hue range end")->capture_default_str();
  cmd->add_option("--sat-min", args->hsv.saturation_min, "minimum saturation [0, 1]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--val-min", args->hsv.value_min, "minimum value [0, 1]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--color-model", args->color_model,
                  "hsv: the HSV box above; hue-histogram: a hue histogram learnt from the first frame in which the "
                  "HSV box finds the ball, back-projected from then on")
      ->capture_default_str();
  cmd->add_option("--hist-bins", args->hist_bins, "hue-histogram bins over 0..360 deg")
      ->check(CLI::Range(2, 180))
      ->capture_default_str();
  cmd->callback([args] { run_ball(*args); });
}

}  // namespace stereoguide::cli
