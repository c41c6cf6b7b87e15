#pragma once
// The demo's stages (demo_report.hpp), one file each (demo_<stage>.cpp). A stage writes its
// pictures and JSON under DIR/<stage>/, returns its section of the report and the rows it adds to
// the report's summary table (capability, result, target, verdict).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "stereoguide/report/html_report.hpp"
#include "stereoguide/sim/scene_file.hpp"

namespace stereoguide::report {

struct StageContext {
  std::filesystem::path out_dir;
  bool quick = false;
  std::uint64_t seed = 1;
  bool show_progress = false;
  // The default scene, rendered once by the scene stage and measured by the stairs stage.
  const sim::SceneFile* scene = nullptr;
  const sim::RenderedScene* rendered = nullptr;
};

struct StageOutput {
  Section section;
  std::vector<std::vector<std::string>> summary_rows;
  std::string headline;
};

StageOutput run_scene_stage(const StageContext& context);
StageOutput run_calibration_stage(const StageContext& context);
StageOutput run_stairs_stage(const StageContext& context);
StageOutput run_approach_stage(const StageContext& context);
StageOutput run_grasp_stage(const StageContext& context);
StageOutput run_handeye_stage(const StageContext& context);

// "ok" when the measured value meets the target, "MISSED" otherwise (shown in the summary).
std::string verdict(bool met);
// Shell-quoted path for the commands shown beside each panel.
std::string shell_path(const std::filesystem::path& path);
// Writes JSON (pretty) atomically.
void write_stage_json(const std::filesystem::path& path, const nlohmann::json& value);

}  // namespace stereoguide::report
