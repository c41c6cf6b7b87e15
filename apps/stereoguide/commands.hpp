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
void add_rectify_command(CLI::App& app);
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
[[noreturn]] void not_yet_available(const std::string& command);

// The results document of a Monte-Carlo command (DESIGN.md "Side effects": a result document is
// written only when asked). Registers --results-doc PATH (aliases --results, --results-md) and
// --no-results on `cmd`.
struct ResultsDocOption {
  std::string path;
  bool disabled = false;
  const CLI::Option* given = nullptr;  // set by add_results_doc_options: was --results-doc passed?
};
void add_results_doc_options(CLI::App& cmd, ResultsDocOption& option, const std::string& what);
// The document to update: the path given with --results-doc, nullopt when none is given (or with
// --no-results). Whatever the current directory holds, nothing is written unasked, so running a
// command inside a clone leaves its tracked files alone. A --results-doc that is a directory, or
// whose directory does not exist, is an Error. Call before the experiment runs, so a bad path
// fails in a second, not after the run.
std::optional<std::filesystem::path> results_doc_target(const ResultsDocOption& option);

// Option checks with a plain message ("must be positive, got -1"); CLI11's own print DBL_MAX.
CLI::Validator positive_number();
CLI::Validator non_negative_number();
// A number in [lo, hi], with a plain message ("must be in [0.001, 10000], got 1e-308").
CLI::Validator number_in_range(double lo, double hi);
// One strict parse for every numeric option of every command (called once, after all commands are
// registered): integers in decimal without a leading zero, range-checked as 64-bit before CLI11
// narrows them (`--seed -1`, `--seed 18446744073709551616`, `--seed ""` and `--trials 010` are
// refused); floating-point values finite and decimal.
void harden_numeric_options(CLI::App& app);
// Refuses an empty item in a value of any comma-separated list option of `app`
// (`--speed-mps 0.1,,0.2`), which CLI11 drops silently. Throws UsageError naming the option.
void check_list_arguments(const CLI::App& app, int argc, const char* const* argv);
// Registers every command on the root app (main and the CLI fuzzer share it).
void add_all_commands(CLI::App& app);

// --threads for the Monte-Carlo commands: 0 = all cores; a negative count is a usage error.
void add_threads_option(CLI::App& cmd, int& threads);

}  // namespace stereoguide::cli
