#include "commands.hpp"

namespace stereoguide::cli {

void add_ball_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("ball", "Track a red ball in stereo: one JSON object per frame");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("ball", 5); });
}

}  // namespace stereoguide::cli
