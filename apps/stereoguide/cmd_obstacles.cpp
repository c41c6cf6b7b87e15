// `stereoguide obstacles`: off-floor regions from the floor homography (issue 4, METHODS A3).
#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/obstacles/obstacle_json.hpp"
#include "stereoguide/obstacles/off_plane_segmentation.hpp"

namespace stereoguide::cli {

void add_obstacles_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("obstacles", "Segment off-floor structure with the floor homography");
  struct Args {
    std::string rig, left, right, json, overlay;
    int min_area_px = 150;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--rig", args->rig, "Rig file (with ground_plane; see `stereoguide ground`)")
      ->required();
  cmd->add_option("--left", args->left, "Left image")->required();
  cmd->add_option("--right", args->right, "Right image")->required();
  cmd->add_option("--json", args->json, "Write the JSON here instead of stdout");
  cmd->add_option("--overlay", args->overlay, "Write an overlay PNG of the off-floor regions");
  cmd->add_option("--min-area", args->min_area_px, "Smallest region kept (pixels)")
      ->check(CLI::Range(1, 1 << 30));
  cmd->callback([args] {
    // Outputs checked before any work (core/output_files.hpp), staged, committed together.
    OutputFiles outputs;
    add_stereo_inputs(outputs, args->rig, args->left, args->right);
    Output* overlay = add_image_output(outputs, args->overlay, "--overlay");
    Output& json = add_json_output(outputs, args->json);
    // A monochrome camera's images are fine here (converted to BGR), unlike for `stairs`.
    const FloorStereoInput in = read_floor_stereo_input(args->rig, args->left, args->right);
    const StereoRig& rig = in.rig;
    const cv::Mat &left = in.left, &right = in.right;
    obstacles::OffPlaneOptions o;
    o.min_area_px = args->min_area_px;
    const auto res = obstacles::segment_off_plane(rig, left, right, o);
    const nlohmann::json j = obstacles::off_plane_json(res);
    if (overlay) overlay->write_image(obstacles::draw_off_plane_overlay(left, res));
    write_json(json, j);
    outputs.commit();
  });
}

}  // namespace stereoguide::cli
