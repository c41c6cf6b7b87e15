// stereoguide sim stairs: Monte-Carlo humanoid stair approach (issue 6). Parses, runs
// experiments::run_stair_approach_experiment, prints JSON, writes its docs/results.md section.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"
#include "stereoguide/core/progress.hpp"
#include "stereoguide/core/results_doc.hpp"
#include "stereoguide/experiments/stair_approach_experiment.hpp"

namespace stereoguide::cli {

namespace {

struct SimStairsOptions {
  int trials = 20;
  std::uint64_t seed = 1;
  std::string strategy;    // empty: all
  std::string perception;  // empty: rendered when available, else synthetic
  std::string source = "floor_constraint";
  int stage_steps = 4;
  int threads = 0;
  std::string json_path;
  ResultsDocOption results;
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
    if (!s)
      throw Error("unknown strategy '" + o.strategy + "' (open_loop, staged, every_step)",
                  "--strategy");
    cfg.strategies = {*s};
  }
  if (o.perception.empty()) {
    cfg.perception = experiments::rendered_stair_perception_available()
                         ? experiments::StairPerception::rendered
                         : experiments::StairPerception::synthetic;
    if (cfg.perception == experiments::StairPerception::synthetic) {
      std::cerr << "note: the `stairs` pipeline is not built in; using --perception synthetic\n";
    }
  } else {
    const auto p = experiments::stair_perception_from_string(o.perception);
    if (!p)
      throw Error("unknown perception '" + o.perception + "' (synthetic, rendered)",
                  "--perception");
    cfg.perception = *p;
  }
  const auto src = experiments::stair_source_from_string(o.source);
  if (!src)
    throw Error("unknown source '" + o.source + "' (floor_constraint, triangulation, combined)",
                "--source");
  cfg.source = *src;

  OutputFiles outputs;  // checked now, not after the run
  Output& json = add_json_output(outputs, o.json_path);
  const auto results_doc = results_doc_target(o.results);
  ProgressBar bar("sim stairs", cfg.trials * static_cast<int>(cfg.strategies.size()));
  cfg.progress = bar.callback();
  const experiments::StairApproachExperimentResult result =
      experiments::run_stair_approach_experiment(cfg);
  bar.finish();
  std::cerr << "sim stairs: " << result.trials.size() << " runs in " << result.seconds << " s\n";
  write_json(json, experiments::to_json(result));
  outputs.commit();

  if (results_doc) {
    const std::filesystem::path& md_path = *results_doc;
    const std::filesystem::path fig_dir = md_path.parent_path() / "results";
    std::filesystem::create_directories(fig_dir);
    // One section (and one set of figures) per perception and measurement source, so that the
    // source comparison runs do not overwrite the main (floor-constraint) result.
    std::string tag = experiments::to_string(cfg.perception);
    if (cfg.source != experiments::StairMeasurementSource::floor_constraint) {
      tag += ", ";
      tag += experiments::to_string(cfg.source);
    }
    std::string suffix = "_" + std::string(experiments::to_string(cfg.perception));
    if (cfg.source != experiments::StairMeasurementSource::floor_constraint) {
      suffix += "_";
      suffix += experiments::to_string(cfg.source);
    }
    const std::string trajectory = "sim_stairs_trajectory" + suffix + ".png";
    const std::string scatter = "sim_stairs_error_vs_distance" + suffix + ".png";
    const std::string strip = "sim_stairs_overlays" + suffix + ".png";
    // The trial shown: the first one (every strategy of it); the overlay strip re-runs its staged
    // (or only) strategy with the detector's overlays kept.
    write_image_file(fig_dir / trajectory, experiments::top_down_picture(result, 0));
    write_image_file(fig_dir / scatter, experiments::error_vs_distance_plot(result));
    std::string md = experiments::to_markdown(result, command_line);
    md += "\n![final error against start distance](results/" + scatter + ")\n\n";
    md += "![top-down trajectories of trial 0](results/" + trajectory + ")\n";
    // The overlay strip for the main (floor-constraint) rendered run only: the images do not depend
    // on the source.
    if (cfg.perception == experiments::StairPerception::rendered &&
        cfg.source == experiments::StairMeasurementSource::floor_constraint) {
      const navigation::MeasurementStrategy shown =
          std::find(cfg.strategies.begin(), cfg.strategies.end(),
                    navigation::MeasurementStrategy::staged) != cfg.strategies.end()
              ? navigation::MeasurementStrategy::staged
              : cfg.strategies.front();
      const cv::Mat overlays = experiments::overlay_strip(cfg, 0, shown, 4, 320);
      if (!overlays.empty()) {
        write_image_file(fig_dir / strip, overlays);
        md += "\n![detector overlays along trial 0 (";
        md += navigation::to_string(shown);
        md += "), first to last look, true camera-to-baseline distance in the corner](results/" +
              strip + ")\n";
      }
    }
    update_results_section(md_path, std::string("sim stairs (") + tag + ")", md);
  }
}

}  // namespace

void add_sim_stairs_command(CLI::App& sim) {
  auto* cmd = sim.add_subcommand(
      "stairs", "Monte-Carlo humanoid stair approach with staged stereo correction");
  auto o = std::make_shared<SimStairsOptions>();
  cmd->add_option("--trials", o->trials, "number of random start poses (2–6 m, ±30° yaw)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed; trial i is seeded from (seed, i)")
      ->capture_default_str();
  cmd->add_option("--strategy", o->strategy,
                  "open_loop | staged | every_step (default: all on the same trials)");
  cmd->add_option(
      "--perception", o->perception,
      "rendered (ray-cast images → stairs pipeline) | synthetic (no images; default when the "
      "pipeline is not built in)");
  cmd->add_option("--source", o->source, "floor_constraint | triangulation | combined")
      ->capture_default_str();
  cmd->add_option("--stage-steps", o->stage_steps, "K of the staged strategy")
      ->capture_default_str();
  add_threads_option(*cmd, o->threads);
  cmd->add_option("--json", o->json_path, "write the JSON here instead of stdout");
  add_results_doc_options(*cmd, o->results, "`sim stairs (<perception>)`");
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
