#include "commands.hpp"

namespace stereoguide::cli {

void add_sim_stairs_command(CLI::App& sim) {
  auto* cmd = sim.add_subcommand("stairs", "Monte-Carlo humanoid stair approach with staged stereo correction");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("sim stairs", 6); });
}

}  // namespace stereoguide::cli
