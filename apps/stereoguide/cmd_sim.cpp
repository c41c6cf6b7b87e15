#include "commands.hpp"

namespace stereoguide::cli {

void add_sim_command(CLI::App& app) {
  auto* sim = app.add_subcommand(
      "sim", "Simulator: render scenes with exact truth; Monte-Carlo experiments");
  sim->require_subcommand(1);
  add_sim_render_command(*sim);
  add_sim_stairs_command(*sim);
  add_sim_grasp_command(*sim);
  add_sim_handeye_command(*sim);
  add_sim_stair_accuracy_command(*sim);
}

}  // namespace stereoguide::cli
