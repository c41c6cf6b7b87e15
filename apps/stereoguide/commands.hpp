#pragma once
// One file per subcommand (DESIGN.md: the CLI parses, calls the library, prints; no algorithms).
// Each add_*_command registers its options and callback on the root app.
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace stereoguide::cli {

void add_rig_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_calibrate_arm_command(CLI::App& app);
void add_ground_command(CLI::App& app);
void add_stairs_command(CLI::App& app);
void add_obstacles_command(CLI::App& app);
void add_ball_command(CLI::App& app);
void add_sim_command(CLI::App& app);
// `sim` subcommands, one file each (cmd_sim_*.cpp), registered by add_sim_command.
void add_sim_render_command(CLI::App& sim);
void add_sim_stairs_command(CLI::App& sim);
void add_sim_grasp_command(CLI::App& sim);
void add_sim_handeye_command(CLI::App& sim);
void add_sim_stair_accuracy_command(CLI::App& sim);
void add_demo_command(CLI::App& app);

// Thrown by a subcommand whose capability has not landed yet: exit code 2, never a fake result.
struct NotYetAvailable {
  std::string what;
};
[[noreturn]] void not_yet_available(const std::string& command, int issue);

// JSON to stdout (json_path empty or "-") or atomically to a file; pretty-printed, newline-terminated.
void emit_json(const nlohmann::json& value, const std::string& json_path = {});

}  // namespace stereoguide::cli
