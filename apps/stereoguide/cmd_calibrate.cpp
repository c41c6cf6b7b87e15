#include "commands.hpp"

namespace stereoguide::cli {

void add_calibrate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate", "Calibrate a stereo pair from chessboard images (opencv or the paper's EKF)");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("calibrate", 3); });
}

}  // namespace stereoguide::cli
