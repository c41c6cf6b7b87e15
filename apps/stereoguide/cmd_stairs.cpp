#include "commands.hpp"

namespace stereoguide::cli {

void add_stairs_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("stairs", "Detect a stair and measure its baseline, step height, distance and yaw");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("stairs", 4); });
}

}  // namespace stereoguide::cli
