// Demo stage "stairs": paper A's stair measurement (METHODS A3–A5) on the default scene — what the
// detector found, drawn on the image, against the scene's truth.
#include <cmath>

#include "report/demo_stages.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/experiments/stair_accuracy_experiment.hpp"
#include "stereoguide/report/vega_charts.hpp"
#include "stereoguide/sim/truth.hpp"
#include "stereoguide/stairs/stair_detector.hpp"

namespace stereoguide::report {

namespace {

std::string estimate_cell(const std::optional<stairs::StairEstimate>& e,
                          double (*pick)(const stairs::StairEstimate&), int decimals) {
  if (!e) return "–";
  const double v = pick(*e);
  return std::isfinite(v) ? fixed(v, decimals) : "–";
}

double distance_of(const stairs::StairEstimate& e) { return e.distance_m; }
double yaw_of(const stairs::StairEstimate& e) { return e.yaw_deg; }
double height_mm_of(const stairs::StairEstimate& e) {
  return e.step_height_m ? *e.step_height_m * 1000 : NAN;
}

}  // namespace

StageOutput run_stairs_stage(const StageContext& context) {
  const auto dir = context.out_dir / "stairs";
  std::filesystem::create_directories(dir);
  const auto& images = context.rendered->images;
  const StereoRig& rig = context.rendered->rig;
  const auto obs = stairs::detect_stairs(rig, images.left, images.right);
  write_image_atomically(dir / "overlay.png", stairs::draw_stair_overlay(images.left, obs));
  const auto truth = sim::stair_measurement_truth(context.scene->scene.stairs.at(0), rig.left,
                                                  context.scene->T_world_left);

  Table table;
  table.header = {"quantity", "truth", "floor constraint", "triangulation", "combined ± 1σ"};
  const std::optional<stairs::StairEstimate> combined =
      obs.found ? std::optional<stairs::StairEstimate>(obs.combined) : std::nullopt;
  auto combined_cell = [&](double (*pick)(const stairs::StairEstimate&), double sigma,
                           int decimals) {
    std::string s = estimate_cell(combined, pick, decimals);
    if (combined) {
      s += " ± ";
      s += fixed(sigma, decimals);
    }
    return s;
  };
  table.rows = {
      {"distance m", fixed(truth.distance_m, 4),
       estimate_cell(obs.floor_constraint, distance_of, 4),
       estimate_cell(obs.triangulation, distance_of, 4),
       combined_cell(distance_of, obs.uncertainty.distance_m, 4)},
      {"yaw deg", fixed(truth.yaw_deg, 3), estimate_cell(obs.floor_constraint, yaw_of, 3),
       estimate_cell(obs.triangulation, yaw_of, 3),
       combined_cell(yaw_of, obs.uncertainty.yaw_deg, 3)},
      {"step height mm", fixed(truth.step_height_m * 1000, 1),
       estimate_cell(obs.floor_constraint, height_mm_of, 1),
       estimate_cell(obs.triangulation, height_mm_of, 1),
       combined_cell(height_mm_of, obs.uncertainty.step_height_m.value_or(NAN) * 1000, 1)},
      {"time ms (one core)", "", "", "", fixed(obs.timing.total_ms, 1)},
  };

  Panel panel;
  panel.title = "The stair in the default scene";
  panel.text =
      "Colour candidates that stand off the floor (the floor homography warps the right image onto "
      "the left), "
      "Gauss + Canny edges, Hough lines with the enhanced peak detector, the baseline refined to "
      "sub-pixel, "
      "its ends matched by SAD in a small region of the right image. Distance and yaw from the "
      "floor "
      "constraint and, separately, from triangulated end points.";
  panel.image = Image{"stairs/overlay.png", "detected stair lines, baseline and end points"};
  panel.table = table;
  const auto scene_dir = context.out_dir / "scene";
  panel.commands = {"stereoguide stairs --rig " + shell_path(scene_dir / "rig.yaml") + " --left " +
                    shell_path(scene_dir / "left.png") + " --right " +
                    shell_path(scene_dir / "right.png") + " --overlay overlay.png"};

  // Paper A Fig. 12: error against distance for the floor constraint, plain triangulation and
  // dense SGBM + plane fit on the same rendered pairs (random heads within the ranges).
  experiments::StairAccuracyConfig sweep;
  sweep.distances_m = {1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0};
  sweep.detections_per_distance = context.quick ? 2 : 9;
  sweep.seed = context.seed;
  sweep.separation_rises_m.clear();  // the peak-separation study is in docs/results.md
  const auto accuracy = experiments::run_stair_accuracy_experiment(sweep);
  write_stage_json(dir / "accuracy.json", experiments::to_json(accuracy));
  Table sweep_table;
  sweep_table.header = {"distance m", "in view",     "floor %",       "triang. %",
                        "SGBM %",     "floor yaw °", "triang. yaw °", "SGBM yaw °"};
  std::vector<XYPoint> sweep_points;
  double worst_floor_pct = 0;
  for (const auto& row : accuracy.rows) {
    std::vector<std::string> cells = {fixed(row.distance_m, 1), std::to_string(row.trials)};
    for (int m = 0; m < experiments::kStairMethods; ++m) {
      cells.push_back(row.found[m] ? fixed(row.mean_abs_distance_pct[m], 3) : "–");
    }
    for (int m = 0; m < experiments::kStairMethods; ++m) {
      cells.push_back(row.found[m] ? fixed(row.mean_abs_yaw_deg[m], 2) : "–");
      if (row.found[m]) {
        sweep_points.push_back({experiments::to_string(static_cast<experiments::StairMethod>(m)),
                                row.distance_m, std::max(1e-4, row.mean_abs_distance_pct[m])});
      }
    }
    if (row.found[0]) worst_floor_pct = std::max(worst_floor_pct, row.max_abs_distance_pct[0]);
    sweep_table.rows.push_back(std::move(cells));
  }
  Panel fig12;
  fig12.title = "Error against distance (paper A Fig. 12)";
  fig12.text =
      "Mean |distance error| per method at each distance on the same rendered pairs; heads drawn "
      "at random within "
      "height 1.4–1.7 m, pitch 20–35°, baseline 6–12 cm, focal 500–750 px. At 1 m most heads "
      "cannot see the "
      "baseline at all (counted as not in view).";
  fig12.chart = Chart{xy_chart("Stair distance error", {"distance (m)", "mean |error| (%, log)"},
                               sweep_points, true, true)};
  fig12.table = sweep_table;
  std::string sweep_command = "stereoguide sim stair-accuracy --detections ";
  sweep_command += std::to_string(sweep.detections_per_distance);
  sweep_command += " --seed ";
  sweep_command += std::to_string(sweep.seed);
  sweep_command += " --json accuracy.json --no-results";
  fig12.commands = {sweep_command};

  StageOutput out;
  out.section = {"stairs",
                 "Stair measurement",
                 "Paper A measures the stair's baseline (where the first riser meets the floor), "
                 "its distance, yaw "
                 "and step height from one stereo pair.",
                 {panel, fig12}};
  std::string sweep_measured = "worst ";
  sweep_measured += fixed(worst_floor_pct, 3);
  sweep_measured += " % over 1–4 m (";
  sweep_measured += std::to_string(accuracy.trials.size());
  sweep_measured += " pairs)";
  out.summary_rows.push_back({"stair distance, floor constraint, 1–4 m", sweep_measured, "≤ 0.5 %",
                              verdict(worst_floor_pct <= 0.5)});
  if (!obs.found) {
    out.summary_rows.push_back(
        {"stair measurement (default scene)", "not found: " + obs.reason, "found", verdict(false)});
    out.headline = "stairs: not found (" + obs.reason + ")";
    return out;
  }
  const double distance_error =
      std::abs(obs.combined.distance_m - truth.distance_m) / truth.distance_m;
  const double yaw_error = std::abs(obs.combined.yaw_deg - truth.yaw_deg);
  std::string measured = "distance ";
  measured += fixed(distance_error * 100, 3);
  measured += " %, yaw ";
  measured += fixed(yaw_error, 3);
  measured += "°";
  out.summary_rows.push_back({"stair measurement (default scene)", measured, "≤ 0.5 %, ≤ 0.5°",
                              verdict(distance_error <= 0.005 && yaw_error <= 0.5)});
  out.headline = "stairs: " + measured;
  return out;
}

}  // namespace stereoguide::report
