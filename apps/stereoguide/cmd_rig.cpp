#include "commands.hpp"

namespace stereoguide::cli {

void add_rig_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("rig", "Validate and summarise a rig file (or OpenCV's intrinsics.yml/extrinsics.yml pair)");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("rig", 2); });
}

}  // namespace stereoguide::cli
