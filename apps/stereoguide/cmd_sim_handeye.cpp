#include "commands.hpp"

namespace stereoguide::cli {

void add_sim_handeye_command(CLI::App& sim) {
  auto* cmd = sim.add_subcommand("handeye", "Paper B's hand-eye accuracy experiment with an active stereo head");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("sim handeye", 7); });
}

}  // namespace stereoguide::cli
