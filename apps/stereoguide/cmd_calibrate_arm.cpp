#include "commands.hpp"

namespace stereoguide::cli {

void add_calibrate_arm_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate-arm", "Arm-to-reference transform from known arm moves (METHODS A2)");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("calibrate-arm", 3); });
}

}  // namespace stereoguide::cli
