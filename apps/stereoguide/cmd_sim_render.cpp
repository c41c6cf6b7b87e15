// `stereoguide sim render`: render a scene file (docs/scene-format.md) to a stereo pair with its
// rig and exact truth. Thin: reading, rendering and writing are stereoguide/sim/scene_file.hpp.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/sim/scene_file.hpp"
#include "stereoguide/sim/walk.hpp"
#include "stereoguide/stream/euroc_recording.hpp"

namespace stereoguide::cli {

namespace {
struct SimRenderOptions {
  std::string scene_path;
  std::string out_dir;
  std::uint64_t seed = 0;
  CLI::Option* seed_option = nullptr;
  bool walk = false;
  sim::WalkOptions walk_options;
};

// --walk: one rendered pair per step of a walk toward the stair, as an EuRoC recording.
void render_walk(const SimRenderOptions& options) {
  OutputFiles outputs;
  outputs.add_input(options.scene_path, "--scene");
  sim::validate_walk_options(options.walk_options);
  stream::EurocRecordingWriter recording(outputs, options.out_dir, "--out");
  const std::filesystem::path dir(options.out_dir);
  Output& rig_file = outputs.add((dir / "rig.yaml").string(), "--out");
  Output& truth = outputs.add((dir / "truth.jsonl").string(), "--out");
  sim::SceneFile scene = sim::read_scene_file(options.scene_path);
  if (options.seed_option->count() > 0) scene.render.seed = options.seed;
  const std::uint64_t seed = scene.render.seed;
  const sim::WalkOptions& walk = options.walk_options;
  for (int k = 0; k < walk.frames; ++k) {
    sim::SceneFile frame = scene;
    frame.T_world_left = sim::walk_pose(scene, walk, k);
    frame.render.seed = seed + static_cast<std::uint64_t>(k);  // fresh noise on every frame
    const auto rendered = sim::render_scene_file(frame);
    const auto t_ns = static_cast<std::int64_t>(std::llround(k * 1e9 / walk.fps));
    if (k == 0) rig_file.write(rig_file_text(rendered.rig, ".yaml", rig_file.path().given));
    recording.add_pair(t_ns, rendered.images.left, rendered.images.right);
    truth.write(sim::walk_truth_record(rendered, k, static_cast<double>(t_ns) / 1e9).dump() + "\n");
  }
  recording.finish();
  outputs.commit();
  std::cerr << "wrote " << walk.frames << " pairs to " << options.out_dir
            << " (cam0/, cam1/, rig.yaml, truth.jsonl)\n";
}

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
  cmd->add_flag("--walk", options->walk,
                "Render a walk toward the scene's stair instead of one pair: DIR/cam0/data.csv, "
                "DIR/cam0/data/<ns>.png, the same for cam1 (a recording in the EuRoC/ASL layout, "
                "replayed with --recording DIR), DIR/rig.yaml and DIR/truth.jsonl (one line per "
                "frame: the true stair distance, yaw, step height and whether it is fully in "
                "view)");
  cmd->add_option("--frames", options->walk_options.frames, "--walk: number of frames")
      ->capture_default_str();
  cmd->add_option("--walk-m", options->walk_options.walk_m,
                  "--walk: distance walked from the first frame to the last (metres, along the "
                  "camera's heading)")
      ->capture_default_str();
  cmd->add_option("--fps", options->walk_options.fps, "--walk: frame rate (timestamps)")
      ->capture_default_str();
  cmd->callback([options] {
    if (options->walk) return render_walk(*options);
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
