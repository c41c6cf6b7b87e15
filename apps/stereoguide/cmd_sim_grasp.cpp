#include "commands.hpp"

namespace stereoguide::cli {

void add_sim_grasp_command(CLI::App& sim) {
  auto* cmd = sim.add_subcommand("grasp", "Monte-Carlo moving-ball tracking and grasping");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("sim grasp", 5); });
}

}  // namespace stereoguide::cli
