// stereoguide sim stairs: Monte-Carlo humanoid stair approach (issue 6). Parses, runs
// experiments::run_stair_approach_experiment, prints JSON, writes its docs/results.md section.
#include <algorithm>
#include <filesystem>
#include <iomanip>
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
  std::vector<std::string> filters{"variance"};
  double fraction = 0.5;
  int threads = 0;
  std::string json_path;
  ResultsDocOption results;
};

// One row per filter and strategy, the same trials under each filter.
nlohmann::json filter_comparison(
    const std::vector<experiments::StairApproachExperimentResult>& results) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : results)
    for (const auto& [strategy, s] : r.summary)
      rows.push_back({{"filter", navigation::filter_name(r.config.controller.averaging.rule)},
                      {"strategy", strategy},
                      {"trials", s.trials},
                      {"success_rate", s.success_rate},
                      {"median_clearance_error_m", s.median_clearance_error_m},
                      {"p95_clearance_error_m", s.p95_clearance_error_m},
                      {"p95_yaw_error_deg", s.p95_yaw_error_deg}});
  return rows;
}

std::string filter_comparison_markdown(const nlohmann::json& rows, double fraction) {
  std::ostringstream md;
  md << std::fixed << std::setprecision(2);
  md << "Drift-correction filters on the same trials (`paper`: fixed fraction a = " << fraction
     << ", `mean`: running mean, `variance`: variance-weighted):\n\n"
     << "| filter | strategy | success | median \\|clearance error\\| (mm) | p95 (mm) | "
        "p95 \\|yaw error\\| (°) |\n"
     << "|---|---|---|---|---|---|\n";
  for (const auto& row : rows)
    md << "| `" << row["filter"].get<std::string>() << "` | " << row["strategy"].get<std::string>()
       << " | " << std::setprecision(0) << 100 * row["success_rate"].get<double>() << " % | "
       << std::setprecision(1) << 1000 * row["median_clearance_error_m"].get<double>() << " | "
       << 1000 * row["p95_clearance_error_m"].get<double>() << " | "
       << row["p95_yaw_error_deg"].get<double>() << " |\n";
  return md.str();
}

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
  std::vector<navigation::FractionRule> rules;
  for (const std::string& name : o.filters) {
    const auto rule = navigation::fraction_rule_from_filter_name(name);
    if (!rule) throw Error("unknown filter '" + name + "' (paper, mean, variance)", "--filter");
    if (std::find(rules.begin(), rules.end(), *rule) != rules.end())
      throw Error("the filter " + name + " is listed twice", "--filter");
    rules.push_back(*rule);
  }
  if (rules.empty()) throw Error("needs at least one filter", "--filter");
  if (!(o.fraction > 0 && o.fraction <= 1)) throw Error("must lie in (0, 1]", "--fraction");
  cfg.controller.averaging.fixed_fraction = o.fraction;

  OutputFiles outputs;  // checked now, not after the run
  Output& json = add_json_output(outputs, o.json_path);
  const auto results_doc = results_doc_target(o.results);
  // Each filter runs the same trials (trial i is seeded from (seed, i), whatever the filter); the
  // JSON's trials and summary are the first filter's, `filter_comparison` has every filter's.
  const int runs_per_filter = cfg.trials * static_cast<int>(cfg.strategies.size());
  ProgressBar bar("sim stairs", runs_per_filter * static_cast<int>(rules.size()));
  std::vector<experiments::StairApproachExperimentResult> results;
  for (const navigation::FractionRule rule : rules) {
    cfg.controller.averaging.rule = rule;
    const int done_before = runs_per_filter * static_cast<int>(results.size());
    cfg.progress = [&bar, done_before](int done, int) { bar.set(done_before + done); };
    results.push_back(experiments::run_stair_approach_experiment(cfg));
  }
  bar.finish();
  const experiments::StairApproachExperimentResult& result = results.front();
  cfg = result.config;
  double seconds = 0;
  for (const auto& r : results) seconds += r.seconds;
  std::cerr << "sim stairs: " << runs_per_filter * results.size() << " runs in " << seconds
            << " s\n";
  nlohmann::json j = experiments::to_json(result);
  const nlohmann::json comparison = filter_comparison(results);
  j["filter_comparison"] = comparison;
  write_json(json, j);
  outputs.commit();
  if (results.size() > 1) std::cerr << filter_comparison_markdown(comparison, o.fraction);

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
    // A filter comparison is its own section too.
    if (o.filters != std::vector<std::string>{"variance"}) {
      std::string names;
      for (const auto& r : results)
        names += (names.empty() ? "" : "-") +
                 std::string(navigation::filter_name(r.config.controller.averaging.rule));
      tag += ", filters " + names;
      suffix += "_filters_" + names;
    }
    const std::string trajectory = "sim_stairs_trajectory" + suffix + ".png";
    const std::string scatter = "sim_stairs_error_vs_distance" + suffix + ".png";
    const std::string strip = "sim_stairs_overlays" + suffix + ".png";
    // The trial shown: the first one (every strategy of it); the overlay strip re-runs its staged
    // (or only) strategy with the detector's overlays kept.
    write_image_file(fig_dir / trajectory, experiments::top_down_picture(result, 0));
    write_image_file(fig_dir / scatter, experiments::error_vs_distance_plot(result));
    std::string md = experiments::to_markdown(result, command_line);
    if (results.size() > 1) md += "\n" + filter_comparison_markdown(comparison, o.fraction);
    md += "\n![final error against start distance](results/" + scatter + ")\n\n";
    md += "![top-down trajectories of trial 0](results/" + trajectory + ")\n";
    // The overlay strip for the main (floor-constraint) rendered run only: the images do not depend
    // on the source.
    if (cfg.perception == experiments::StairPerception::rendered &&
        cfg.source == experiments::StairMeasurementSource::floor_constraint &&
        o.filters == std::vector<std::string>{"variance"}) {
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
  cmd->add_option("--filter", o->filters,
                  "drift-correction filter(s), comma-separated, run on the same trials: paper "
                  "(step-wise fractional averaging with the fixed fraction --fraction, as the "
                  "paper prints it) | mean (running mean) | variance (variance-weighted, the "
                  "default); the JSON's trials and summary are the first filter's, "
                  "filter_comparison lists every filter's")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--fraction", o->fraction, "the paper filter's fixed fraction a, in (0, 1]")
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
    if (o->filters != std::vector<std::string>{"variance"}) {
      line << " --filter ";
      for (std::size_t i = 0; i < o->filters.size(); ++i) line << (i ? "," : "") << o->filters[i];
    }
    if (o->fraction != 0.5) line << " --fraction " << o->fraction;
    run(*o, line.str());
  });
}

}  // namespace stereoguide::cli
