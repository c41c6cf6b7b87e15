#pragma once
// `stereoguide demo` (issue 8): the whole system on embedded default scenes, in one report a
// person can read. Stages, each a section of DIR/index.html with its pictures, numbers and the
// commands that reproduce them:
//   scene        render the default scene (humanoid head, green stair, red ball)
//   calibration  render chessboard views, calibrate them (OpenCV and the paper's EKF) vs truth
//   stairs       measure the stair (paper A) on the scene, and error against distance
//   approach     the staged stair approach against open loop and every-step (paper A)
//   grasp        track and grasp the moving ball (paper A)
//   handeye      paper B's accuracy experiment (Figs. 2–5)
// --quick shrinks every Monte-Carlo stage so the whole run takes under a minute here.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "stereoguide/core/progress.hpp"

namespace stereoguide::report {

struct DemoOptions {
  std::filesystem::path out_dir = "stereoguide-report";
  bool quick = false;
  std::uint64_t seed = 1;
  bool show_progress = ProgressBar::stderr_is_terminal();
};

struct DemoStageSummary {
  std::string stage;
  std::string headline;  // one line for the terminal summary
  double seconds = 0;
};

struct DemoResult {
  std::filesystem::path index_html;
  std::vector<DemoStageSummary> stages;
  double seconds = 0;
};

// Runs every stage and writes the report. A stage that throws gets a section saying why and a
// MISSED row; the others still run, the page is written, and then Error names the failed stages.
DemoResult run_demo(const DemoOptions& options);

}  // namespace stereoguide::report
