// stereoguide sim grasp: Monte-Carlo moving-ball tracking and grasping (issue 5, METHODS A7).
// Parses, runs experiments::run_grasp_experiment, prints JSON, writes its docs/results.md section
// (table, success-rate plot, one trial's track overlay).
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"
#include "stereoguide/core/results_doc.hpp"
#include "stereoguide/experiments/grasp_experiment.hpp"

namespace stereoguide::cli {
namespace {

struct SimGraspOptions {
  int trials = 20;
  std::uint64_t seed = 1;
  std::vector<double> speeds{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  std::string prediction = "both";
  std::string perception = "rendered";
  int threads = 0;
  double max_time_s = 8.0;
  std::string json_path;
  ResultsDocOption results;
};

void run(const SimGraspOptions& o, const std::string& command_line) {
  experiments::GraspExperimentConfig cfg;
  if (o.trials < 1) throw Error("--trials must be at least 1", "--trials");
  if (o.speeds.empty()) throw Error("--speed-mps needs at least one speed", "--speed-mps");
  for (std::size_t i = 0; i < o.speeds.size(); ++i) {
    if (!(o.speeds[i] > 0 && o.speeds[i] <= 5))
      throw Error("speeds must lie in (0, 5] m/s", "--speed-mps");
    // The same speed twice would run the same seeded trials twice and report two identical rows.
    for (std::size_t j = 0; j < i; ++j)
      if (o.speeds[j] == o.speeds[i])
        throw Error("the speed " + std::to_string(o.speeds[i]) + " m/s is listed twice",
                    "--speed-mps");
  }
  // Finite: a trial that never grasps runs until max_time_s.
  if (!(o.max_time_s > 0 && o.max_time_s <= 3600))
    throw Error("--max-time-s must lie in (0, 3600] s", "--max-time-s");
  OutputFiles outputs;  // checked now, not after the whole Monte-Carlo run
  Output& json = add_json_output(outputs, o.json_path);
  cfg.trials = o.trials;
  cfg.seed = o.seed;
  cfg.speeds_mps = o.speeds;
  cfg.threads = o.threads;
  cfg.max_time_s = o.max_time_s;
  const auto pred = experiments::grasp_predictions_from_string(o.prediction);
  if (!pred)
    throw Error("unknown prediction mode '" + o.prediction + "' (on, off, both)", "--prediction");
  cfg.predictions = *pred;
  const auto perc = experiments::grasp_perception_from_string(o.perception);
  if (!perc)
    throw Error("unknown perception '" + o.perception + "' (rendered, synthetic)", "--perception");
  cfg.perception = *perc;

  const auto results_doc = results_doc_target(o.results);
  const experiments::GraspExperimentResult result = experiments::run_grasp_experiment(cfg);
  std::cerr << "sim grasp: " << result.trials.size() << " runs in " << result.seconds << " s on "
            << result.threads_used << " threads\n";
  write_json(json, experiments::to_json(result));
  outputs.commit();

  if (results_doc) {
    const std::filesystem::path& md_path = *results_doc;
    const std::filesystem::path fig_dir = md_path.parent_path() / "results";
    std::filesystem::create_directories(fig_dir);
    const std::string tag = experiments::to_string(cfg.perception);
    std::string plot = "sim_grasp_success_";
    plot += tag;
    plot += ".png";
    std::string overlay = "sim_grasp_track_";
    overlay += tag;
    overlay += ".png";
    write_image_file(fig_dir / plot, experiments::success_rate_plot(result));
    // The trial shown: trial 0 at the fastest speed ≤ 0.5 m/s with the first prediction mode.
    std::size_t shown = 0;
    double best = -1;
    for (std::size_t i = 0; i < result.trials.size(); ++i) {
      const auto& t = result.trials[i];
      if (t.trial == 0 && t.prediction == cfg.predictions.front() && t.speed_mps <= 0.5 + 1e-9 &&
          t.speed_mps > best) {
        best = t.speed_mps;
        shown = i;
      }
    }
    write_image_file(fig_dir / overlay, experiments::grasp_track_overlay(result, shown));
    std::string md = experiments::to_markdown(result, command_line);
    md += "\n![grasp success rate against ball speed](results/" + plot + ")\n\n";
    md += "![one trial's ball track in the left camera](results/" + overlay + ")\n";
    std::string section = "sim grasp (";
    section += tag;
    section += ")";
    update_results_section(md_path, section, md);
  }
}

}  // namespace

void add_sim_grasp_command(CLI::App& sim) {
  auto* cmd = sim.add_subcommand(
      "grasp", "Monte-Carlo moving-ball tracking and grasping (head follow + arm intercept)");
  auto o = std::make_shared<SimGraspOptions>();
  cmd->add_option("--trials", o->trials, "trials per speed and prediction mode")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed; trial i is seeded from (seed, i)")
      ->capture_default_str();
  cmd->add_option("--speed-mps", o->speeds,
                  "nominal ball speeds, comma-separated (default 0.1,0.2,…,1.0)")
      ->delimiter(',');
  cmd->add_option("--prediction", o->prediction,
                  "on | off | both (arm to the Kalman-predicted intercept or to the "
                  "current estimate)")
      ->capture_default_str();
  cmd->add_option("--perception", o->perception,
                  "rendered (ray-cast 640x480 stereo -> ball tracker) | synthetic (no images: true "
                  "centre + pixel noise, "
                  "for big sweeps)")
      ->capture_default_str();
  cmd->add_option("--max-time-s", o->max_time_s,
                  "give up a trial after this long (s, at most 3600)")
      ->capture_default_str();
  add_threads_option(*cmd, o->threads);
  cmd->add_option("--json", o->json_path, "write the JSON here instead of stdout");
  add_results_doc_options(*cmd, o->results, "`sim grasp (<perception>)`");
  cmd->callback([o] {
    std::ostringstream line;
    line << "stereoguide sim grasp --trials " << o->trials << " --seed " << o->seed;
    const SimGraspOptions defaults;
    if (o->speeds != defaults.speeds) {
      line << " --speed-mps ";
      for (std::size_t i = 0; i < o->speeds.size(); ++i) line << (i ? "," : "") << o->speeds[i];
    }
    if (o->prediction != "both") line << " --prediction " << o->prediction;
    line << " --perception " << o->perception;
    if (o->max_time_s != defaults.max_time_s) line << " --max-time-s " << o->max_time_s;
    run(*o, line.str());
  });
}

}  // namespace stereoguide::cli
