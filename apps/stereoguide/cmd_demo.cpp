#include "commands.hpp"

namespace stereoguide::cli {

void add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Run the whole system on embedded default scenes and write an HTML report");
  cmd->allow_extras();
  cmd->callback([] { not_yet_available("demo", 8); });
}

}  // namespace stereoguide::cli
