// `stereoguide obstacles`: off-floor regions from the floor homography (issue 4, METHODS A3).
#include "cli_outputs.hpp"
#include "cli_stream.hpp"
#include "commands.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/camera/rig_formats.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/obstacles/obstacle_json.hpp"
#include "stereoguide/obstacles/off_plane_segmentation.hpp"

namespace stereoguide::cli {

void add_obstacles_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "obstacles",
      "Segment off-floor structure with the floor homography: one JSON object for one pair, "
      "JSON Lines (one record per pair, with frame and t_s) for a stream");
  struct Args {
    std::string rig, overlay;
    SourceArgs source;
    int min_area_px = 150;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--rig", args->rig, "Rig file (with ground_plane; see `stereoguide ground`)")
      ->required();
  add_source_options(*cmd, args->source);
  cmd->add_option("--overlay", args->overlay,
                  "Write an overlay PNG of the off-floor regions (one pair only)");
  cmd->add_option("--min-area", args->min_area_px, "Smallest region kept (pixels)")
      ->check(CLI::Range(1, 1 << 30));
  cmd->callback([args] {
    const SourceArgs& src = args->source;
    // Outputs checked before any work (core/output_files.hpp), staged, committed together.
    OutputFiles outputs;
    const PerceptionFiles files = add_perception_files(outputs, args->rig, src, args->overlay);
    const bool single = files.single_pair;
    Output* overlay = files.overlay;
    Output& json = files.json;
    obstacles::OffPlaneOptions o;
    o.min_area_px = args->min_area_px;
    if (!single) {
      const StereoRig rig = load_rig(args->rig);
      check_floor_rig(rig, args->rig);
      run_stream_command(src, rig, json, [&](const robot::StereoFrame& f) {
        const auto res = obstacles::segment_off_plane(rig, f.left, f.right, o);
        return Measurement{obstacles::off_plane_json(res), !res.regions.empty()};
      });
      outputs.commit();
      return;
    }
    // A monochrome camera's images are fine here (converted to BGR), unlike for `stairs`.
    const FloorStereoInput in = read_floor_stereo_input(args->rig, src.left, src.right);
    const StereoRig& rig = in.rig;
    const cv::Mat &left = in.left, &right = in.right;
    const auto res = obstacles::segment_off_plane(rig, left, right, o);
    const nlohmann::json j = obstacles::off_plane_json(res);
    if (overlay) overlay->write_image(obstacles::draw_off_plane_overlay(left, res));
    write_json(json, j);
    outputs.commit();
  });
}

}  // namespace stereoguide::cli
