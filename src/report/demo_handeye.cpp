// Demo stage "handeye": paper B's accuracy experiment (METHODS B3; paper B Figs. 2–5) — an arm
// brings a plate's corner onto a target corner through an uncalibrated verging, zooming stereo
// head; errors per axis against the error a one-pixel image error would cause.
#include <cmath>

#include "report/demo_stages.hpp"
#include "stereoguide/core/progress.hpp"
#include "stereoguide/experiments/handeye_experiment.hpp"
#include "stereoguide/report/vega_charts.hpp"

namespace stereoguide::report {

namespace {
const char* const kAxisNames[3] = {"X (along the baseline)", "Y (vertical)", "Z (depth)"};

std::string focal_label(double focal_mm) { return experiments::focal_text(focal_mm) + " mm"; }
}  // namespace

StageOutput run_handeye_stage(const StageContext& context) {
  const auto dir = context.out_dir / "handeye";
  experiments::HandeyeExperimentConfig config;
  config.trials = context.quick ? 3 : 20;
  config.seed = context.seed;
  ProgressBar bar("  hand-eye trials",
                  config.trials * static_cast<int>(config.focal_mm.size() * config.modes.size()),
                  context.show_progress);
  config.progress = bar.callback();
  const auto result = experiments::run_handeye_experiment(config);
  bar.finish();
  write_stage_json(dir / "handeye.json", experiments::to_json(result));

  Table table;
  table.header = {"focal",       "mode",    "converged",   "X max|e| mm", "X bound",
                  "Y max|e| mm", "Y bound", "Z max|e| mm", "Z bound"};
  bool within_bound = true;
  double worst_45 = 0, worst_mean_45 = 0;
  std::vector<Panel> panels;
  for (const auto mode : config.modes) {
    std::vector<BarValue> bars;
    std::vector<BarLimit> limits;
    for (const auto& s : result.settings) {
      if (s.mode != mode) continue;
      std::vector<std::string> row = {focal_label(s.focal_mm), experiments::to_string(s.mode),
                                      std::to_string(s.converged) + "/" + std::to_string(s.trials)};
      for (int a = 0; a < 3; ++a) {
        const auto& ax = s.axes[static_cast<std::size_t>(a)];
        if (s.converged == 0) {  // no error to show: not zeros, which would read as perfect
          row.push_back("—");
          row.push_back(fixed(ax.expected_max_mm, 3));
          within_bound = false;
          continue;
        }
        const double max_abs = std::max(std::abs(ax.max_pos_mm), std::abs(ax.max_neg_mm));
        row.push_back(fixed(max_abs, 3));
        row.push_back(fixed(ax.expected_max_mm, 3));
        within_bound = within_bound && max_abs <= ax.expected_max_mm;
        if (s.focal_mm == config.focal_mm.back()) {
          worst_45 = std::max(worst_45, max_abs);
          worst_mean_45 = std::max(worst_mean_45, std::abs(ax.mean_mm));
        }
        bars.push_back({kAxisNames[a], focal_label(s.focal_mm), "max +", ax.max_pos_mm});
        bars.push_back({kAxisNames[a], focal_label(s.focal_mm), "max −", ax.max_neg_mm});
        bars.push_back({kAxisNames[a], focal_label(s.focal_mm), "mean", ax.mean_mm});
        bars.push_back({kAxisNames[a], focal_label(s.focal_mm), "std", ax.std_mm});
        limits.push_back({kAxisNames[a], focal_label(s.focal_mm), ax.expected_max_mm});
      }
      table.rows.push_back(std::move(row));
    }
    Panel panel;
    panel.title = std::string("Positioning error, ") + experiments::to_string(mode) + " cameras";
    panel.text =
        "Per axis in the head's frame (overshoot positive), per focal length; the dashed red ticks "
        "are the error "
        "a one-pixel image error would cause at that focal length, baseline and depth (the paper's "
        "comparison).";
    std::string title = "Final error per axis (";
    title += experiments::to_string(mode);
    title += ")";
    panel.chart = Chart{grouped_bar_chart(title, "focal length", "error (mm)", bars, limits)};
    panels.push_back(std::move(panel));
  }
  // What limits the error: per axis, the spread of the error, of its side-face part (the plates'
  // 1 mm edges: each camera sees the opposite side face, fixed in mm) and of the rest, which is
  // what a longer focal length can shrink.
  {
    std::vector<XYPoint> points;
    Table limits;
    limits.header = {"focal", "axis", "std mm", "side faces mm", "rest mm"};
    for (const auto& s : result.settings) {
      if (s.mode != config.modes.front()) continue;
      for (int a = 0; a < 3; ++a) {
        const std::string axis = std::string(1, "XYZ"[a]);
        if (a != 1) {  // Y: its side-face part is ~0.03 mm, the chart would only repeat the table
          points.push_back(
              {axis + " error", s.focal_mm, s.axes[static_cast<std::size_t>(a)].std_mm});
          points.push_back({axis + " side-face part", s.focal_mm, s.side_face_std_mm[a]});
          points.push_back({axis + " rest", s.focal_mm, s.without_side_face_std_mm[a]});
        }
        limits.rows.push_back(
            {focal_label(s.focal_mm), axis, fixed(s.axes[static_cast<std::size_t>(a)].std_mm, 3),
             fixed(s.side_face_std_mm[a], 3), fixed(s.without_side_face_std_mm[a], 3)});
      }
    }
    Panel panel;
    panel.title = std::string("What limits the error (") +
                  experiments::to_string(config.modes.front()) + " cameras)";
    panel.text =
        "Spread of the final error per axis, split into the part the plates' side faces cause "
        "(each camera sees the "
        "opposite 1 mm edge, so a silhouette corner is not the same 3-D point in both images: "
        "fixed in mm) and the "
        "rest (image noise, sampling, the map), which shrinks with focal length.";
    panel.chart = Chart{xy_chart("Error spread against focal length",
                                 {"focal length (mm)", "std (mm)"}, points, true)};
    panel.table = limits;
    panels.push_back(std::move(panel));
  }
  // The table sits beside the first chart; the last panel carries the commands.
  panels.front().table = table;
  std::string command = "stereoguide sim handeye --trials ";
  command += std::to_string(config.trials);
  command += " --seed ";
  command += std::to_string(config.seed);
  command += " --mode both --json handeye.json --no-results";
  panels.back().commands = {command};

  StageOutput out;
  std::string intro =
      "No camera calibration: relative stereo disparity makes a pseudo-3D image error, a 3×3 "
      "image-to-robot map "
      "learned from three moves and kept current by Broyden updates drives the arm "
      "(docs/methods.md "
      "B1–B3). ";
  intro += std::to_string(config.trials);
  intro += " trials per setting, ";
  intro += experiments::to_string(config.corners);
  intro += " corners.";
  out.section = {"handeye", "Hand-eye coordination (paper B)", intro, panels};
  std::string measured = "45 mm: max |e| ";
  measured += fixed(worst_45, 3);
  measured += " mm, max |mean| ";
  measured += fixed(worst_mean_45, 3);
  measured += " mm; ";
  measured += within_bound ? "all within" : "NOT all within";
  measured += " the 1-px bound";
  out.summary_rows.push_back({"hand-eye (uncalibrated)", measured,
                              "≤ 1 px bound; 45 mm max ≤ 1 mm, |mean| ≤ 0.3 mm",
                              verdict(within_bound && worst_45 <= 1.0 && worst_mean_45 <= 0.3)});
  out.headline = "handeye: " + measured;
  return out;
}

}  // namespace stereoguide::report
