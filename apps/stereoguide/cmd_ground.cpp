#include "commands.hpp"

namespace stereoguide::cli {

void add_ground_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("ground", "Add the floor plane to a rig file (chessboard on the floor, or head height and pitch)");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("ground", 3); });
}

}  // namespace stereoguide::cli
