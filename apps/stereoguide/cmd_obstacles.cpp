#include "commands.hpp"

namespace stereoguide::cli {

void add_obstacles_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("obstacles", "Segment off-floor structure with the floor homography");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("obstacles", 4); });
}

}  // namespace stereoguide::cli
