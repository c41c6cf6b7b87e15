// stereoguide ball --rig rig.yaml --left GLOB|VIDEO|INDEX --right GLOB|VIDEO|INDEX
//                  [--json FILE] [--overlay-dir DIR] [--fps F] [--hue-min-deg H --hue-max-deg H
//                  ...]
//                  [--color-model hsv|hue-histogram] [--hist-bins N]
// One JSON object per frame (JSON Lines): frame, time_s, found, status, center_left_px,
// position_m (this frame's stereo measurement, left camera frame), filtered_position_m and
// velocity_mps (the Kalman filter after this frame; null on a track's first frame), radius_m;
// predicted_position_m when the filter coasts. Without a ball every measured field is null (never
// an invented position).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/ball/ball_json.hpp"
#include "stereoguide/ball/ball_overlay.hpp"
#include "stereoguide/ball/stereo_ball_tracker.hpp"
#include "stereoguide/ball/video_stereo_source.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/rig_formats.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"

namespace stereoguide::cli {
namespace {

struct BallArgs {
  std::string rig, left, right, json, overlay_dir;
  std::vector<std::string> left_values, right_values;  // more than one: a glob the shell expanded
  double fps = 30;
  // Nearer than the tracker's 0.3 m default: a ball held at 0.3 m fitted at 0.2999 m was dropped.
  double min_depth_m = 0.2, max_depth_m = 8.0;
  ball::HsvRange hsv;
  std::string color_model = "hsv";
  int hist_bins = 30;
};

// True when all three channels are equal (a greyscale file read as BGR): no hue, no ball.
bool is_grey(const cv::Mat& bgr) {
  cv::Mat ch[3];
  cv::split(bgr, ch);
  return cv::countNonZero(ch[0] != ch[1]) == 0 && cv::countNonZero(ch[1] != ch[2]) == 0;
}

void track(const BallArgs& a, const StereoRig& rig, ball::StereoBallTracker& tracker,
           OutputFiles& outputs, Output& json);

void run_ball(const BallArgs& a) {
  // Every output declared before the sequence is read (core/output_files.hpp): JSON Lines stream
  // to stdout (or a pipe) as they come; a --json FILE and the overlays are staged and appear
  // together at the end, and a run that fails part-way leaves none of them, overwrites no earlier
  // run's, and removes an --overlay-dir it created.
  OutputFiles outputs;
  add_rig_input(outputs, a.rig);
  Output& json = add_json_output(outputs, a.json);
  if (!a.overlay_dir.empty()) outputs.add_directory(a.overlay_dir, "--overlay-dir");
  const StereoRig rig = load_rig(a.rig);
  for (const auto& [value, option] : {std::pair{a.hsv.hue_min_deg, "--hue-min-deg"},
                                      std::pair{a.hsv.hue_max_deg, "--hue-max-deg"}})
    if (!std::isfinite(value)) throw Error("must be a hue in degrees", option);
  ball::BallTrackerOptions options;
  if (!(a.min_depth_m > 0 && a.max_depth_m > a.min_depth_m && std::isfinite(a.max_depth_m)))
    throw Error("need 0 < --min-depth-m < --max-depth-m (finite)", "--min-depth-m/--max-depth-m");
  options.min_depth_m = a.min_depth_m;
  options.max_depth_m = a.max_depth_m;
  options.color = ball::ColorModel(a.hsv);
  if (a.color_model == "hue-histogram") {
    options.learn_hue_histogram_bins = a.hist_bins;
  } else if (a.color_model != "hsv") {
    throw Error("unknown colour model '" + a.color_model + "' (hsv, hue-histogram)",
                "--color-model");
  }
  ball::StereoBallTracker tracker(rig, options);
  track(a, rig, tracker, outputs, json);
  outputs.commit();
}

void track(const BallArgs& a, const StereoRig& rig, ball::StereoBallTracker& tracker,
           OutputFiles& outputs, Output& json) {
  auto source = ball::open_stereo_source(a.left, a.right, a.fps);
  bool first = true;
  int frames = 0, found = 0, unmatched = 0;
  while (auto frame = source->next()) {
    if (frame->left.size() != rig.image_size())
      throw Error("frame size " + std::to_string(frame->left.cols) + "x" +
                      std::to_string(frame->left.rows) + " differs from the rig's " +
                      std::to_string(rig.image_size().width) + "x" +
                      std::to_string(rig.image_size().height),
                  frame->left_name + " (frame " + std::to_string(frame->index) + ")");
    if (frame->left.type() != CV_8UC3)
      throw Error("expected 8-bit colour images", frame->left_name);
    if (first)
      for (const auto& [image, name] : {std::pair{&frame->left, &frame->left_name},
                                        std::pair{&frame->right, &frame->right_name}})
        if (is_grey(*image))
          std::cerr << "note: " << *name
                    << " is greyscale: a ball is found by its colour, so no frame of a "
                    << "greyscale sequence will find one\n";
    first = false;
    const ball::BallFrame f = tracker.process(frame->left, frame->right, frame->time_s);
    ++frames;
    found += f.found() ? 1 : 0;
    unmatched += f.status == ball::BallStatus::no_stereo_match ? 1 : 0;
    json.write(ball::ball_frame_json(f).dump() + "\n");
    if (!a.overlay_dir.empty()) {
      // The frames are inputs too: an overlay must never replace one of them.
      outputs.add_input(frame->left_name, "--left");
      outputs.add_input(frame->right_name, "--right");
      char name[64];
      std::snprintf(name, sizeof name, "ball_%06d.png", f.frame);
      const std::filesystem::path path = std::filesystem::path(a.overlay_dir) / name;
      outputs.add(path.string(), "--overlay-dir", {.format = OutputFormat::image})
          .write_image(ball::draw_ball_overlay(frame->left, f, rig, tracker.track_radius_m()));
    }
  }
  // An empty sequence still gives its (empty) --json file.
  if (!json.written()) json.write("");
  // Seen on the left but never on the right's epipolar band: the usual cause is a swapped pair or
  // another rig's calibration, which otherwise only shows as no_stereo_match on every line.
  if (found == 0 && unmatched > 0)
    std::cerr << "note: a ball was seen in the left images but never matched in the right ones ("
              << unmatched << " of " << frames << " frames): are --left and --right swapped, or is "
              << a.rig << " another rig's calibration?\n";
}

}  // namespace

void add_ball_command(CLI::App& app) {
  auto args = std::make_shared<BallArgs>();
  auto* cmd = app.add_subcommand(
      "ball", "Track a red ball in stereo: one JSON object per frame (JSON Lines)");
  cmd->add_option("--rig", args->rig, "rig file (OpenCV YAML)")->required();
  cmd->add_option("--left", args->left_values,
                  "left images (glob, quoted), a video file, or a camera index")
      ->required()
      ->type_name("TEXT");
  cmd->add_option("--right", args->right_values,
                  "right images (glob, quoted), a video file, or a camera index")
      ->required()
      ->type_name("TEXT");
  cmd->add_option("--json", args->json,
                  "write the JSON Lines to FILE (atomically) instead of stdout");
  cmd->add_option("--overlay-dir", args->overlay_dir,
                  "write annotated left frames ball_NNNNNN.png here");
  cmd->add_option(
         "--fps", args->fps,
         "frame rate of image sequences (timestamps; videos use their own; 0.001 to 10000)")
      ->check(number_in_range(1e-3, 1e4))
      ->capture_default_str();
  cmd->add_option(
         "--min-depth-m", args->min_depth_m,
         "nearest ball centre searched (left camera z); a closer ball is reported as not found")
      ->capture_default_str();
  cmd->add_option("--max-depth-m", args->max_depth_m, "farthest ball centre searched")
      ->capture_default_str();
  cmd->add_option("--hue-min-deg", args->hsv.hue_min_deg, "ball hue range start (wraps through 0)")
      ->capture_default_str();
  cmd->add_option("--hue-max-deg", args->hsv.hue_max_deg, "ball hue range end")
      ->capture_default_str();
  cmd->add_option("--sat-min", args->hsv.saturation_min, "minimum saturation [0, 1]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--val-min", args->hsv.value_min, "minimum value [0, 1]")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--color-model", args->color_model,
                  "hsv: the HSV box above; hue-histogram: a hue histogram learnt from the first "
                  "frame in which the "
                  "HSV box finds the ball, back-projected from then on")
      ->capture_default_str();
  cmd->add_option("--hist-bins", args->hist_bins, "hue-histogram bins over 0..360 deg")
      ->check(CLI::Range(2, 180))
      ->capture_default_str();
  cmd->callback([args] {
    // An unquoted glob is expanded by the shell into many file names; CLI11 alone would only list
    // them as "not expected". Each option takes them all, and this says what happened.
    for (auto [values, option] :
         {std::pair{&args->left_values, "--left"}, std::pair{&args->right_values, "--right"}}) {
      if (values->size() == 1) continue;
      std::string what = option;
      what += " takes one glob, video or camera index, not " + std::to_string(values->size()) +
              " arguments ('";
      what += values->front() + "', '" + (*values)[1] + "'" + (values->size() > 2 ? ", …" : "");
      what += "): quote globs, e.g. --left 'l_*.png', so that the shell does not expand them";
      throw CLI::ValidationError(what);
    }
    args->left = args->left_values.front();
    args->right = args->right_values.front();
    run_ball(*args);
  });
}

}  // namespace stereoguide::cli
