#include "stereoguide/report/demo_report.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <ctime>
#include <functional>
#include <string_view>

#include "report/demo_stages.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::report {

std::string verdict(bool met) { return met ? "ok" : "MISSED"; }

std::string shell_path(const std::filesystem::path& path) {
  const std::string text = path.string();
  const bool plain = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("_./+,:=@%-").find(c) != std::string_view::npos;
  });
  if (plain) return text;
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'')
      quoted += "'\\''";
    else
      quoted += c;
  }
  quoted += "'";
  return quoted;
}

void write_stage_json(const std::filesystem::path& path, const nlohmann::json& value) {
  std::filesystem::create_directories(path.parent_path());
  std::string text = value.dump(2);
  text += '\n';
  write_text_atomically(path, text);
}

namespace {

std::string timestamp_utc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M UTC", &tm);
  return buffer;
}

}  // namespace

DemoResult run_demo(const DemoOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (std::filesystem::exists(options.out_dir) && !std::filesystem::is_directory(options.out_dir)) {
    throw Error("report directory exists and is not a directory", options.out_dir.string());
  }
  std::filesystem::create_directories(options.out_dir);
  // The page appears only when every stage has finished: an old page would otherwise point at a
  // mix of old and new files while this run is going, or after it failed.
  std::filesystem::remove(options.out_dir / "index.html");

  const sim::SceneFile scene = sim::default_scene_file(options.seed);
  const sim::RenderedScene rendered = sim::render_scene_file(scene);
  StageContext context{options.out_dir,       options.quick, options.seed,
                       options.show_progress, &scene,        &rendered};

  Report report;
  report.title = "stereoguide demo report";
  report.subtitle = "Stereo-vision guidance of robots, run end to end in the simulator: ";
  report.subtitle += timestamp_utc();
  if (options.quick) report.subtitle += " (--quick: small Monte-Carlo runs)";
  report.subtitle += ", seed ";
  report.subtitle += std::to_string(options.seed);
  report.subtitle += ".";
  report.summary.header = {"capability", "measured", "target", "verdict"};

  using StageFn = StageOutput (*)(const StageContext&);
  const std::vector<std::pair<const char*, StageFn>> stages = {
      {"scene", run_scene_stage},   {"calibration", run_calibration_stage},
      {"stairs", run_stairs_stage}, {"approach", run_approach_stage},
      {"grasp", run_grasp_stage},   {"handeye", run_handeye_stage}};

  DemoResult result;
  std::vector<std::string> failed;
  int index = 0;
  for (const auto& [name, run] : stages) {
    ++index;
    if (options.show_progress) {
      std::fprintf(stderr, "[%d/%zu] %s\n", index, stages.size(), name);
    }
    const auto stage_start = std::chrono::steady_clock::now();
    StageOutput output;
    try {
      output = run(context);
    } catch (const std::exception& e) {
      // One failed stage must not hide the others: its section says what went wrong, the
      // summary marks it, and the command still exits non-zero after writing the page.
      output.section = {name, name, std::string("This stage failed: ") + e.what(), {}};
      output.summary_rows.push_back(
          {name, std::string("stage failed: ") + e.what(), "runs", verdict(false)});
      output.headline = std::string(name) + ": FAILED (" + e.what() + ")";
      failed.push_back(name);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
    for (auto& row : output.summary_rows) report.summary.rows.push_back(std::move(row));
    output.section.text += output.section.text.empty() ? "" : " ";
    output.section.text += "(stage time ";
    output.section.text += format_duration(seconds);
    output.section.text += ")";
    report.sections.push_back(std::move(output.section));
    result.stages.push_back({name, output.headline, seconds});
  }
  result.index_html = write_report(options.out_dir, report);
  if (!failed.empty()) {
    std::string what = "demo stage failed:";
    for (const auto& f : failed) {
      what += ' ';
      what += f;
    }
    what += " (the report says why)";
    throw Error(what, result.index_html.string());
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace stereoguide::report
