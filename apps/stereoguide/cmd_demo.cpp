// `stereoguide demo`: for now renders the embedded default scene (a humanoid head 1.6 m up, a green
// three-step stair 2 m ahead, a red ball) into DIR with its rig, truth and the scene file itself;
// later issues make it the full report.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "stereoguide/sim/scene_file.hpp"

namespace stereoguide::cli {

namespace {
struct DemoOptions {
  std::string out_dir = "stereoguide-report";
  std::uint64_t seed = 0;
};
}  // namespace

void add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand(
      "demo",
      "Render the embedded default scene (humanoid stereo head, green stair 2 m ahead, red ball) into\n"
      "DIR: left.png, right.png, rig.yaml, truth.json and scene.yaml (edit it and re-render with\n"
      "`stereoguide sim render --scene DIR/scene.yaml --out DIR2`). Prints where the files went.");
  cmd->add_option("--out", options->out_dir, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--seed", options->seed, "Noise seed")->capture_default_str();
  cmd->callback([options] {
    const sim::SceneFile scene = sim::default_scene_file(options->seed);
    const auto rendered = sim::render_scene_file(scene);
    auto written = sim::write_rendered_scene(options->out_dir, rendered);
    const std::filesystem::path scene_path = std::filesystem::path(options->out_dir) / "scene.yaml";
    sim::write_scene_file(scene_path, scene);
    written.push_back(scene_path);
    std::cout << "stereoguide demo: rendered the default scene (more of the report comes in later issues)\n";
    for (const auto& path : written) std::cout << "  " << path.string() << "\n";
  });
}

}  // namespace stereoguide::cli
