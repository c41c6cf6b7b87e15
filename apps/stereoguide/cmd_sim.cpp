#include "commands.hpp"

namespace stereoguide::cli {

void add_sim_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("sim", "Simulator: render scenes; Monte-Carlo experiments (stairs, grasp, handeye)");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("sim", 2); });
}

}  // namespace stereoguide::cli
