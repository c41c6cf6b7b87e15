// `stereoguide sim render`: render a scene file (docs/scene-format.md) to a stereo pair with its
// rig and exact truth. Thin: reading, rendering and writing are stereoguide/sim/scene_file.hpp.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "stereoguide/sim/scene_file.hpp"

namespace stereoguide::cli {

namespace {
struct SimRenderOptions {
  std::string scene_path;
  std::string out_dir;
  std::uint64_t seed = 0;
  CLI::Option* seed_option = nullptr;
};
}  // namespace

void add_sim_render_command(CLI::App& sim) {
  auto options = std::make_shared<SimRenderOptions>();
  auto* cmd = sim.add_subcommand("render",
                                 "Render a scene file to DIR/left.png, DIR/right.png (8-bit BGR), "
                                 "DIR/rig.yaml (the scene's rig,\n"
                                 "plus the exact ground plane when the floor is on) and "
                                 "DIR/truth.json (poses, chessboard corners,\n"
                                 "stair key points and measurements, sphere centres and "
                                 "silhouettes, plate corners: world and left\n"
                                 "camera frames in metres, both images in pixels, with "
                                 "visibility). All four files are written or\n"
                                 "none. Scene format: docs/scene-format.md.");
  cmd->add_option("--scene", options->scene_path, "Scene file (YAML or JSON, docs/scene-format.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out_dir, "Output directory (created if missing)")->required();
  options->seed_option = cmd->add_option("--seed", options->seed,
                                         "Noise seed (overrides render.seed of the scene file)");
  cmd->callback([options] {
    // All four outputs declared (checked) before the render, written together at the end.
    OutputFiles outputs;
    outputs.add_input(options->scene_path, "--scene");
    const auto files = sim::add_rendered_scene_outputs(outputs, options->out_dir, "--out");
    sim::SceneFile scene = sim::read_scene_file(options->scene_path);
    if (options->seed_option->count() > 0) scene.render.seed = options->seed;
    const auto rendered = sim::render_scene_file(scene);
    sim::write_rendered_scene(files, rendered);
    outputs.commit();
    for (const auto& path : files.paths) std::cerr << "wrote " << path.string() << "\n";
  });
}

}  // namespace stereoguide::cli
