// stereoguide sim stair-accuracy: paper A Fig. 12 reproduced (issue 4) — floor constraint vs plain
// triangulation vs dense StereoSGBM + plane fit against distance, and the Hough peak-detector
// study. Parses, runs experiments::run_stair_accuracy_experiment, prints JSON (stdout unless
// --json), writes its docs/results.md section and plot.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"
#include "stereoguide/core/results_doc.hpp"
#include "stereoguide/experiments/stair_accuracy_experiment.hpp"

namespace stereoguide::cli {

namespace {

struct SimStairAccuracyOptions {
  int detections = 9;
  std::vector<double> distances{1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0};
  std::uint64_t seed = 1;
  int threads = 0;
  bool no_sgbm = false;
  std::string json_path;
  ResultsDocOption results;
};

void run(const SimStairAccuracyOptions& o, const std::string& command_line) {
  if (o.detections < 1) throw Error("--detections must be at least 1", "--detections");
  if (o.distances.empty()) throw Error("--distances needs at least one value", "--distances");
  for (double d : o.distances)
    if (!(d > 0.3 && d < 20)) throw Error("distances must lie in (0.3, 20) m", "--distances");
  experiments::StairAccuracyConfig cfg;
  cfg.detections_per_distance = o.detections;
  cfg.distances_m = o.distances;
  cfg.seed = o.seed;
  cfg.threads = o.threads;
  cfg.sgbm = !o.no_sgbm;
  OutputFiles outputs;  // checked now, not after the run
  Output& json = add_json_output(outputs, o.json_path);
  const auto results_doc = results_doc_target(o.results);
  const auto result = experiments::run_stair_accuracy_experiment(cfg);
  std::cerr << "sim stair-accuracy: " << result.trials.size() << " detections in " << result.seconds
            << " s\n";
  write_json(json, experiments::to_json(result));
  outputs.commit();
  if (results_doc) {
    const std::filesystem::path& md_path = *results_doc;
    const std::filesystem::path fig_dir = md_path.parent_path() / "results";
    std::filesystem::create_directories(fig_dir);
    const std::string plot = "stair_accuracy_vs_distance.png";
    write_image_file(fig_dir / plot, experiments::error_vs_distance_plot(result));
    std::string md = experiments::to_markdown(result, command_line);
    md += "\n![mean distance error against distance, three methods](results/" + plot + ")\n";
    update_results_section(md_path, "sim stair-accuracy", md);
  }
}

}  // namespace

void add_sim_stair_accuracy_command(CLI::App& sim) {
  auto* cmd = sim.add_subcommand(
      "stair-accuracy",
      "Paper A Fig. 12: stair error vs distance (floor constraint, triangulation, SGBM + plane "
      "fit) and the Hough peak-detector study");
  auto o = std::make_shared<SimStairAccuracyOptions>();
  cmd->add_option("--detections", o->detections, "rendered detections per distance")
      ->capture_default_str();
  cmd->add_option("--distances", o->distances, "stair distances (m)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed; trial i is seeded from (seed, i)")
      ->capture_default_str();
  add_threads_option(*cmd, o->threads);
  cmd->add_flag("--no-sgbm", o->no_sgbm, "skip the dense StereoSGBM + plane-fit baseline");
  cmd->add_option("--json", o->json_path, "write the JSON here instead of stdout");
  add_results_doc_options(*cmd, o->results, "`sim stair-accuracy`");
  cmd->callback([o] {
    std::ostringstream line;
    line << "stereoguide sim stair-accuracy --detections " << o->detections << " --seed "
         << o->seed;
    line << " --distances";
    for (double d : o->distances) line << ' ' << d;
    if (o->no_sgbm) line << " --no-sgbm";
    run(*o, line.str());
  });
}

}  // namespace stereoguide::cli
