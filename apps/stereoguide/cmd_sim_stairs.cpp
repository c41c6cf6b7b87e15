// stereoguide sim stairs: Monte-Carlo humanoid stair approach (issue 6). Parses, runs
// experiments::run_stair_approach_experiment, prints JSON, writes its docs/results.md section.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/results_doc.hpp"
#include "stereoguide/experiments/stair_approach_experiment.hpp"

namespace stereoguide::cli {

namespace {

struct SimStairsOptions {
  int trials = 20;
  std::uint64_t seed = 1;
  std::string strategy;  // empty: all
  std::string perception;  // empty: rendered when available, else synthetic
  std::string source = "floor_constraint";
  int stage_steps = 4;
  int threads = 0;
  std::string json_path;
  std::string results_path = "docs/results.md";
  bool no_results = false;
};

void run(const SimStairsOptions& o, const std::string& command_line) {
  experiments::StairApproachExperimentConfig cfg;
  if (o.trials < 1) throw Error("--trials must be at least 1", "--trials");
  cfg.trials = o.trials;
  cfg.seed = o.seed;
  cfg.threads = o.threads;
  if (o.stage_steps < 1) throw Error("--stage-steps must be at least 1", "--stage-steps");
  cfg.controller.stage_steps = o.stage_steps;
  if (!o.strategy.empty()) {
    const auto s = navigation::strategy_from_string(o.strategy);
    if (!s) throw Error("unknown strategy '" + o.strategy + "' (open_loop, staged, every_step)", "--strategy");
    cfg.strategies = {*s};
  }
  if (o.perception.empty()) {
    cfg.perception = experiments::rendered_stair_perception_available() ? experiments::StairPerception::rendered
                                                                        : experiments::StairPerception::synthetic;
    if (cfg.perception == experiments::StairPerception::synthetic) {
      std::cerr << "note: the `stairs` pipeline is not built in; using --perception synthetic\n";
    }
  } else {
    const auto p = experiments::stair_perception_from_string(o.perception);
    if (!p) throw Error("unknown perception '" + o.perception + "' (synthetic, rendered)", "--perception");
    cfg.perception = *p;
  }
  const auto src = experiments::stair_source_from_string(o.source);
  if (!src) throw Error("unknown source '" + o.source + "' (floor_constraint, triangulation, combined)", "--source");
  cfg.source = *src;

  const experiments::StairApproachExperimentResult result = experiments::run_stair_approach_experiment(cfg);
  std::cerr << "sim stairs: " << result.trials.size() << " runs in " << result.seconds << " s\n";
  emit_json(experiments::to_json(result), o.json_path);

  if (!o.no_results) {
    const std::filesystem::path md_path(o.results_path);
    const std::filesystem::path fig_dir = md_path.parent_path() / "results";
    std::filesystem::create_directories(fig_dir);
    const std::string trajectory = "sim_stairs_trajectory.png", scatter = "sim_stairs_error_vs_distance.png";
    // The trial shown: the first one (every strategy of it).
    if (!cv::imwrite((fig_dir / trajectory).string(), experiments::top_down_picture(result, 0)) ||
        !cv::imwrite((fig_dir / scatter).string(), experiments::error_vs_distance_plot(result))) {
      throw Error("cannot write figures", fig_dir.string());
    }
    std::string md = experiments::to_markdown(result, command_line);
    md += "\n![final error against start distance](results/" + scatter + ")\n\n";
    md += "![top-down trajectories of trial 0](results/" + trajectory + ")\n";
    update_results_section(md_path, std::string("sim stairs (") + experiments::to_string(cfg.perception) + ")", md);
  }
}

}  // namespace

void add_sim_stairs_command(CLI::App& sim) {
  auto* cmd = sim.add_subcommand("stairs", "Monte-Carlo humanoid stair approach with staged stereo correction");
  auto o = std::make_shared<SimStairsOptions>();
  cmd->add_option("--trials", o->trials, "number of random start poses (2–6 m, ±30° yaw)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed; trial i is seeded from (seed, i)")->capture_default_str();
  cmd->add_option("--strategy", o->strategy, "open_loop | staged | every_step (default: all on the same trials)");
  cmd->add_option("--perception", o->perception,
                  "rendered (ray-cast images → stairs pipeline) | synthetic (no images; default when the "
                  "pipeline is not built in)");
  cmd->add_option("--source", o->source, "floor_constraint | triangulation | combined")->capture_default_str();
  cmd->add_option("--stage-steps", o->stage_steps, "K of the staged strategy")->capture_default_str();
  cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("--json", o->json_path, "write the JSON here instead of stdout");
  cmd->add_option("--results", o->results_path, "markdown file whose `sim stairs` section is replaced")
      ->capture_default_str();
  cmd->add_flag("--no-results", o->no_results, "do not touch the results markdown");
  cmd->callback([o] {
    std::ostringstream line;
    line << "stereoguide sim stairs --trials " << o->trials << " --seed " << o->seed;
    if (!o->strategy.empty()) line << " --strategy " << o->strategy;
    if (!o->perception.empty()) line << " --perception " << o->perception;
    if (o->source != "floor_constraint") line << " --source " << o->source;
    if (o->stage_steps != 4) line << " --stage-steps " << o->stage_steps;
    run(*o, line.str());
  });
}

}  // namespace stereoguide::cli
