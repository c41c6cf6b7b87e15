#pragma once
// One file per subcommand (DESIGN.md: the CLI parses, calls the library, prints; no algorithms).
// Each add_*_command registers its options and callback on the root app.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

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

// The results document of a Monte-Carlo command (DESIGN.md: its latest results are written into
// docs/results.md by the command itself). Registers --results-doc PATH (aliases --results,
// --results-md) and --no-results on `cmd`.
struct ResultsDocOption {
  std::string path = "docs/results.md";
  bool disabled = false;
  const CLI::Option* given = nullptr;  // set by add_results_doc_options: was --results-doc passed?
};
void add_results_doc_options(CLI::App& cmd, ResultsDocOption& option, const std::string& what);
// The document to update: nullopt with --no-results, or with the default path when the current
// directory has no docs/results.md (the command runs outside a clone's root: a note on stderr,
// nothing written there). An explicit --results-doc whose directory does not exist is an Error.
// Call before the experiment runs, so a bad path fails in a second, not after the run.
std::optional<std::filesystem::path> results_doc_target(const ResultsDocOption& option);

// JSON to stdout (json_path empty or "-") or atomically to a file; pretty-printed,
// newline-terminated.
void emit_json(const nlohmann::json& value, const std::string& json_path = {});

// Option checks with a plain message ("must be positive, got -1"); CLI11's own print DBL_MAX.
CLI::Validator positive_number();
CLI::Validator non_negative_number();
// --threads for the Monte-Carlo commands: 0 = all cores; a negative count is a usage error.
void add_threads_option(CLI::App& cmd, int& threads);

// Checks an output file before any work, so a bad path fails before a long run and leaves nothing:
// not empty, not a directory, its directory exists. Throws Error naming `option`.
void require_output_path(const std::string& path, const std::string& option);
// The same for a --json target, where empty or "-" (stdout) pass.
void check_json_target(const std::string& json_path, const std::string& option = "--json");

}  // namespace stereoguide::cli
