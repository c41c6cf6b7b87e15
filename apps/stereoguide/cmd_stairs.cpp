// `stereoguide stairs`: detect a stair and measure it (issue 4; DESIGN.md "Command line").
#include <sstream>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/stairs/stair_detector.hpp"

namespace stereoguide::cli {

namespace {

nlohmann::json vec(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
nlohmann::json px(const Eigen::Vector2d& q) { return {q.x(), q.y()}; }
nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json estimate_json(const stairs::StairEstimate& e, const stairs::StairUncertainty& s) {
  return {{"endpoints_m", {vec(e.endpoints_left_m[0]), vec(e.endpoints_left_m[1])}},
          {"distance_m", e.distance_m},
          {"yaw_deg", e.yaw_deg},
          {"step_height_m", opt(e.step_height_m)},
          {"uncertainty",
           {{"distance_m", s.distance_m},
            {"yaw_deg", s.yaw_deg},
            {"step_height_m", opt(s.step_height_m)}}}};
}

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
      "stairs", "Detect a stair and measure its baseline, step height, distance and yaw");
  struct Args {
    std::string rig, left, right, json, overlay, hsv_low, hsv_high;
    bool no_off_plane = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--rig", args->rig, "Rig file (with ground_plane; see `stereoguide ground`)")
      ->required();
  cmd->add_option("--left", args->left, "Left image")->required();
  cmd->add_option("--right", args->right, "Right image")->required();
  cmd->add_option("--json", args->json, "Write the JSON here instead of stdout");
  cmd->add_option("--overlay", args->overlay, "Write an overlay PNG of what was found");
  cmd->add_option("--hsv-low", args->hsv_low,
                  "Stair colour, lower HSV bound H,S,V (default 35,70,30: green; a low H above the "
                  "high H is a hue "
                  "range through 0, e.g. 170 to 10 for red)");
  cmd->add_option("--hsv-high", args->hsv_high,
                  "Stair colour, upper HSV bound H,S,V (default 90,255,255)");
  cmd->add_flag("--no-off-plane-check", args->no_off_plane,
                "Do not require the colour region to stand off the floor");
  cmd->callback([args] {
    // Outputs checked before any work (core/output_files.hpp), staged, committed together.
    OutputFiles outputs;
    add_stereo_inputs(outputs, args->rig, args->left, args->right);
    Output* overlay = add_image_output(outputs, args->overlay, "--overlay");
    Output& json = add_json_output(outputs, args->json);
    stairs::StairOptions options;
    if (!args->hsv_low.empty()) options.hsv_low = parse_hsv(args->hsv_low, "--hsv-low");
    if (!args->hsv_high.empty()) options.hsv_high = parse_hsv(args->hsv_high, "--hsv-high");
    if (options.hsv_low[1] > options.hsv_high[1] || options.hsv_low[2] > options.hsv_high[2])
      throw Error(
          "the low S and V bounds must not exceed the high ones (only H may wrap through 0)",
          "--hsv-low/--hsv-high");
    // A low H above the high one is a range through 0 (red: 170..10). A wide one is more likely
    // swapped bounds (90..35 would be every hue but green's) than a colour: refuse it.
    if (options.hsv_low[0] > options.hsv_high[0] &&
        180 - options.hsv_low[0] + options.hsv_high[0] > 90)
      throw Error(
          "the low H bound is above the high one and the range through 0 would span more than half "
          "the hue "
          "circle (OpenCV H 0–180): swapped bounds?",
          "--hsv-low/--hsv-high");
    options.require_off_plane = !args->no_off_plane;
    const FloorStereoInput in = read_floor_stereo_input(args->rig, args->left, args->right);
    if (!in.greyscale_path.empty()) throw greyscale_image_error(in.greyscale_path);
    const StereoRig& rig = in.rig;
    const cv::Mat &left = in.left, &right = in.right;
    const auto obs = stairs::detect_stairs(rig, left, right, options);
    nlohmann::json j;
    j["found"] = obs.found;
    j["partial"] = obs.partial;
    if (!obs.found) j["reason"] = obs.reason;
    j["warnings"] = obs.warnings;
    const auto& c = obs.combined;
    j["endpoints_m"] = obs.found
                           ? nlohmann::json{vec(c.endpoints_left_m[0]), vec(c.endpoints_left_m[1])}
                           : nlohmann::json(nullptr);
    j["step_height_m"] = obs.found ? opt(c.step_height_m) : nlohmann::json(nullptr);
    j["distance_m"] = obs.found ? nlohmann::json(c.distance_m) : nlohmann::json(nullptr);
    j["yaw_deg"] = obs.found ? nlohmann::json(c.yaw_deg) : nlohmann::json(nullptr);
    j["uncertainty"] = obs.found
                           ? nlohmann::json{{"distance_m", obs.uncertainty.distance_m},
                                            {"yaw_deg", obs.uncertainty.yaw_deg},
                                            {"step_height_m", opt(obs.uncertainty.step_height_m)}}
                           : nlohmann::json(nullptr);
    nlohmann::json methods = nlohmann::json::object();
    methods["floor_constraint"] =
        obs.found && obs.floor_constraint
            ? estimate_json(*obs.floor_constraint, obs.floor_constraint_sigma)
            : nlohmann::json(nullptr);
    methods["triangulation"] = obs.found && obs.triangulation
                                   ? estimate_json(*obs.triangulation, obs.triangulation_sigma)
                                   : nlohmann::json(nullptr);
    j["method_estimates"] = methods;
    nlohmann::json image = nlohmann::json::object();
    if (obs.baseline_px)
      image["baseline_left_px"] = {px(obs.baseline_px->a), px(obs.baseline_px->b)};
    if (obs.riser_top_px)
      image["riser_top_left_px"] = {px(obs.riser_top_px->a), px(obs.riser_top_px->b)};
    for (int e = 0; e < 2; ++e)
      image["endpoints_right_px"].push_back(
          obs.endpoints_right_px[e] ? px(*obs.endpoints_right_px[e]) : nlohmann::json(nullptr));
    image["hough_lines"] = obs.hough_lines;
    image["epipolar_error_px"] = opt(obs.epipolar_error_px);
    j["image"] = image;
    const auto& t = obs.timing;
    j["timing_ms"] = {{"colour", t.colour_ms}, {"off_plane", t.off_plane_ms},
                      {"edges", t.edges_ms},   {"hough", t.hough_ms},
                      {"lines", t.lines_ms},   {"matching", t.matching_ms},
                      {"total", t.total_ms}};
    if (overlay) overlay->write_image(stairs::draw_stair_overlay(left, obs));
    write_json(json, j);
    outputs.commit();
  });
}

}  // namespace stereoguide::cli
