// `stereoguide stairs`: detect a stair and measure it (issue 4; DESIGN.md "Command line").
#include <sstream>

#include "cli_outputs.hpp"
#include "cli_stream.hpp"
#include "commands.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/rig_formats.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/usage_error.hpp"
#include "stereoguide/navigation/stair_track.hpp"
#include "stereoguide/stairs/stair_detector.hpp"
#include "stereoguide/stairs/stair_json.hpp"

namespace stereoguide::cli {

namespace {

cv::Scalar parse_hsv(const std::string& text, const std::string& option) {
  std::stringstream ss(text);
  double h = 0, s = 0, v = 0;
  char c1 = 0, c2 = 0;
  if (!(ss >> h >> c1 >> s >> c2 >> v) || c1 != ',' || c2 != ',' || !(ss >> std::ws).eof())
    throw Error("expected H,S,V (OpenCV ranges: H 0–180, S and V 0–255), got '" + text + "'",
                option);
  if (!(h >= 0 && h <= 180 && s >= 0 && s <= 255 && v >= 0 && v <= 255))
    throw Error(
        "out of range: H must be in 0–180, S and V in 0–255 (OpenCV HSV), got '" + text + "'",
        option);
  return {h, s, v};
}

}  // namespace

void add_stairs_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "stairs",
      "Detect a stair and measure its baseline, step height, distance and yaw: one JSON object "
      "for one pair, JSON Lines (one record per pair, with frame and t_s) for a stream");
  struct Args {
    std::string rig, overlay, hsv_low, hsv_high;
    SourceArgs source;
    bool no_off_plane = false, track = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--rig", args->rig, "Rig file (with ground_plane; see `stereoguide ground`)")
      ->required();
  add_source_options(*cmd, args->source);
  cmd->add_option("--overlay", args->overlay,
                  "Write an overlay PNG of what was found (one pair only)");
  cmd->add_option("--hsv-low", args->hsv_low,
                  "Stair colour, lower HSV bound H,S,V (default 35,70,30: green; a low H above the "
                  "high H is a hue "
                  "range through 0, e.g. 170 to 10 for red)");
  cmd->add_option("--hsv-high", args->hsv_high,
                  "Stair colour, upper HSV bound H,S,V (default 90,255,255)");
  cmd->add_flag("--no-off-plane-check", args->no_off_plane,
                "Do not require the colour region to stand off the floor");
  cmd->add_flag("--track", args->track,
                "Stream from a standing head: keep one stair estimate over the stream (step-wise "
                "averaging); each record gets `track` (distance_m, yaw_deg, sigma_distance_m, "
                "outcome, accepted) besides the frame's own measurement");
  cmd->callback([args] {
    const SourceArgs& src = args->source;
    // Outputs checked before any work (core/output_files.hpp), staged, committed together.
    OutputFiles outputs;
    const PerceptionFiles files = add_perception_files(outputs, args->rig, src, args->overlay);
    const bool single = files.single_pair;
    Output* overlay = files.overlay;
    Output& json = files.json;
    stairs::StairOptions options;
    if (!args->hsv_low.empty()) options.hsv_low = parse_hsv(args->hsv_low, "--hsv-low");
    if (!args->hsv_high.empty()) options.hsv_high = parse_hsv(args->hsv_high, "--hsv-high");
    stairs::validate_colour_range(options.hsv_low, options.hsv_high, "--hsv-low/--hsv-high");
    options.require_off_plane = !args->no_off_plane;
    if (args->track && single)
      throw UsageError("keeps an estimate over a stream: give a stream source", "--track");
    if (!single) {
      const StereoRig rig = load_rig(args->rig);
      check_floor_rig(rig, args->rig);
      std::optional<navigation::StandingStairTrack> track;
      if (args->track) track.emplace(*rig.ground);
      nlohmann::json tracked = nullptr;  // the filtered stair so far (null before the first)
      run_stream_command(src, rig, json, [&](const robot::StereoFrame& f) {
        const auto obs = stairs::detect_stairs(rig, f.left, f.right, options);
        Measurement m{stairs::stair_observation_json(obs), obs.found};
        if (!track) return m;
        if (obs.found && !obs.partial) {
          const auto& ends = obs.combined.endpoints_left_m;
          const auto t = track->update(ends[0], ends[1], obs.uncertainty.distance_m);
          tracked = {{"distance_m", t.distance_m},
                     {"yaw_deg", t.yaw_deg},
                     {"sigma_distance_m", t.sigma_distance_m ? nlohmann::json(*t.sigma_distance_m)
                                                             : nlohmann::json(nullptr)},
                     {"outcome", navigation::to_string(t.outcome)},
                     {"accepted", t.accepted}};
        }
        m.record["track"] = tracked;
        return m;
      });
      outputs.commit();
      return;
    }
    const FloorStereoInput in = read_floor_stereo_input(args->rig, src.left, src.right);
    if (!in.greyscale_path.empty()) throw greyscale_image_error(in.greyscale_path);
    const StereoRig& rig = in.rig;
    const cv::Mat &left = in.left, &right = in.right;
    const auto obs = stairs::detect_stairs(rig, left, right, options);
    const nlohmann::json j = stairs::stair_observation_json(obs);
    if (overlay) overlay->write_image(stairs::draw_stair_overlay(left, obs));
    write_json(json, j);
    outputs.commit();
  });
}

}  // namespace stereoguide::cli
