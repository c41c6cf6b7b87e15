// Demo stage "approach": paper A's staged stair approach (METHODS A5–A6) with rendered perception,
// against measuring once (open loop) and measuring every step, on the same random starts.
#include <cmath>

#include "report/demo_stages.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/core/progress.hpp"
#include "stereoguide/experiments/stair_approach_experiment.hpp"
#include "stereoguide/report/vega_charts.hpp"

namespace stereoguide::report {

StageOutput run_approach_stage(const StageContext& context) {
  const auto dir = context.out_dir / "approach";
  std::filesystem::create_directories(dir);
  experiments::StairApproachExperimentConfig config;
  config.trials = context.quick ? 3 : 20;
  config.seed = context.seed;
  config.perception = experiments::rendered_stair_perception_available()
                          ? experiments::StairPerception::rendered
                          : experiments::StairPerception::synthetic;
  ProgressBar bar("  stair approach runs",
                  config.trials * static_cast<int>(config.strategies.size()),
                  context.show_progress);
  config.progress = bar.callback();
  const auto result = experiments::run_stair_approach_experiment(config);
  bar.finish();
  write_stage_json(dir / "approach.json", experiments::to_json(result));
  write_image_atomically(dir / "top_down.png", experiments::top_down_picture(result, 0));

  Table table;
  table.header = {"strategy", "success",           "median |clearance err| cm",
                  "p95 cm",   "p95 |yaw err| deg", "measurements"};
  for (const auto strategy : config.strategies) {
    const auto& s = result.summary.at(navigation::to_string(strategy));
    table.rows.push_back({navigation::to_string(strategy), fixed(s.success_rate * 100, 0) + " %",
                          fixed(s.median_clearance_error_m * 100, 2),
                          fixed(s.p95_clearance_error_m * 100, 2), fixed(s.p95_yaw_error_deg, 2),
                          fixed(s.mean_measurements, 1)});
  }
  std::vector<XYPoint> points;
  for (const auto& t : result.trials) {
    // Log scale: open-loop errors are tens of centimetres, staged ones millimetres.
    points.push_back({navigation::to_string(t.strategy), t.start_distance_m,
                      std::max(1e-4, std::abs(t.clearance_error_m)) * 100});
  }

  std::string command = "stereoguide sim stairs --trials ";
  command += std::to_string(config.trials);
  command += " --seed ";
  command += std::to_string(config.seed);
  command += " --perception ";
  command += experiments::to_string(config.perception);
  command += " --json approach.json --no-results";

  Panel errors;
  errors.title = "Final toe-clearance error against start distance";
  errors.text =
      "Each trial starts 2–6 m from the stair, up to 30° off facing it, with a gait that drifts "
      "(scale and turn "
      "bias, per-step noise, head sway). Success: clearance within ±1.5 cm of the target and yaw "
      "within ±2°.";
  errors.chart = Chart{xy_chart("|clearance error| at the step-up",
                                {"start distance (m)", "|error| (cm, log)"}, points, false, true)};
  errors.table = table;
  errors.commands = {command};

  Panel path;
  path.title = "One trial seen from above";
  path.text = "True path and what odometry believed, per strategy; the stair at the top.";
  path.image = Image{"approach/top_down.png", "top-down trajectories of one trial"};

  StageOutput out;
  std::string intro =
      "A humanoid walks to a stair whose pose it does not know exactly; vision corrects its drift "
      "stage by stage. Perception: ";
  intro += experiments::to_string(config.perception);
  intro += ".";
  out.section = {"approach", "Stair approach", intro, {errors, path}};
  const auto& staged = result.summary.at("staged");
  const auto& open = result.summary.at("open_loop");
  std::string measured = "staged ";
  measured += fixed(staged.success_rate * 100, 0);
  measured += " % (p95 ";
  measured += fixed(staged.p95_clearance_error_m * 100, 2);
  measured += " cm); open loop ";
  measured += fixed(open.success_rate * 100, 0);
  measured += " % (p95 ";
  measured += fixed(open.p95_clearance_error_m * 100, 1);
  measured += " cm), ";
  measured += std::to_string(config.trials);
  measured += " trials";
  out.summary_rows.push_back(
      {"staged stair approach", measured, "≥ 95 %, p95 ≤ 1.5 cm",
       verdict(staged.success_rate >= 0.95 && staged.p95_clearance_error_m <= 0.015)});
  out.headline = "approach: " + measured;
  return out;
}

}  // namespace stereoguide::report
