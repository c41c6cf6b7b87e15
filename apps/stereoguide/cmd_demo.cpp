// `stereoguide demo`: the whole system on embedded default scenes, written as one HTML report
// (report/demo_report.hpp does the work; this file parses and prints).
#include <filesystem>
#include <iostream>
#include <memory>
#include <system_error>

#include "commands.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"
#include "stereoguide/core/progress.hpp"
#include "stereoguide/report/demo_report.hpp"

namespace stereoguide::cli {

namespace {
// The report directory must be creatable and writable before minutes of stages run
// (std::filesystem's own messages, e.g. "cannot create directories: Invalid argument []", name
// neither the option nor the problem in words).
void check_report_directory(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw Error("the report directory path is empty", "--out");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error("report directory exists and is not a directory", dir.string());
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    std::string what = "cannot create the report directory";
    if (ec) what += ": " + ec.message();
    throw Error(what, dir.string());
  }
  // The page it will write, checked by the output layer (writable, not a directory), without
  // leaving a probe file in the user's directory.
  classify_output_path((dir / "index.html").string(), "--out");
}
}  // namespace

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
  cmd->add_option("--out", *out_dir, "Report directory (created if missing)")
      ->capture_default_str();
  cmd->add_flag("--quick", options->quick, "Small Monte-Carlo runs (a minute instead of a few)");
  cmd->add_option("--seed", options->seed, "Seed of every random draw (same seed, same report)")
      ->capture_default_str();
  cmd->callback([options, out_dir] {
    options->out_dir = *out_dir;
    check_report_directory(options->out_dir);
    if (!options->show_progress) {
      // No per-stage progress off a terminal: say once that the run takes a while.
      std::cerr << "stereoguide demo: running every stage into " << options->out_dir.string()
                << (options->quick ? " (about a minute)" : " (a few minutes)") << "\n";
    }
    const auto result = report::run_demo(*options);
    std::cout << "stereoguide demo: " << result.stages.size() << " stages in "
              << format_duration(result.seconds) << "\n";
    for (const auto& stage : result.stages) {
      std::cout << "  " << stage.headline << "  [" << format_duration(stage.seconds) << "]\n";
    }
    std::cout << "report: " << result.index_html.string() << "\n";
  });
}

}  // namespace stereoguide::cli
