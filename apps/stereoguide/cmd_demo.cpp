// `stereoguide demo`: the whole system on embedded default scenes, written as one HTML report
// (report/demo_report.hpp does the work; this file parses and prints).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "stereoguide/core/progress.hpp"
#include "stereoguide/report/demo_report.hpp"

namespace stereoguide::cli {

void add_demo_command(CLI::App& app) {
  auto options = std::make_shared<report::DemoOptions>();
  auto out_dir = std::make_shared<std::string>(options->out_dir.string());
  auto* cmd = app.add_subcommand(
      "demo",
      "Run the whole system on embedded default scenes and write a report DIR/index.html:\n"
      "  render the default scene (humanoid stereo head, green stair, red ball);\n"
      "  render chessboards and calibrate them (OpenCV and the paper's EKF) against the truth;\n"
      "  measure the stair; run the staged stair approach against open loop and every step;\n"
      "  track and grasp the moving ball; run paper B's hand-eye accuracy experiment.\n"
      "Each panel shows a picture beside its numbers and the command that reproduces it. Opens\n"
      "offline (the plotting library is written beside the page). Progress goes to stderr when\n"
      "it is a terminal. Default run: a few minutes on 2 cores; --quick: under a minute.");
  cmd->add_option("--out", *out_dir, "Report directory (created if missing)")->capture_default_str();
  cmd->add_flag("--quick", options->quick, "Small Monte-Carlo runs (a minute instead of a few)");
  cmd->add_option("--seed", options->seed, "Seed of every random draw (same seed, same report)")->capture_default_str();
  cmd->callback([options, out_dir] {
    options->out_dir = *out_dir;
    const auto result = report::run_demo(*options);
    std::cout << "stereoguide demo: " << result.stages.size() << " stages in " << format_duration(result.seconds)
              << "\n";
    for (const auto& stage : result.stages) {
      std::cout << "  " << stage.headline << "  [" << format_duration(stage.seconds) << "]\n";
    }
    std::cout << "report: " << result.index_html.string() << "\n";
  });
}

}  // namespace stereoguide::cli
