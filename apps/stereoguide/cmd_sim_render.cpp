#include "commands.hpp"

namespace stereoguide::cli {

void add_sim_render_command(CLI::App& sim) {
  auto* cmd = sim.add_subcommand("render", "Render a scene file to left.png, right.png, rig.yaml and truth.json");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("sim render", 2); });
}

}  // namespace stereoguide::cli
