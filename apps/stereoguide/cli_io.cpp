#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::cli {

void not_yet_available(const std::string& command, int issue) {
  throw NotYetAvailable{"`stereoguide " + command + "` is not yet available (tracked in issue " +
                        std::to_string(issue) + ")"};
}

void add_results_doc_options(CLI::App& cmd, ResultsDocOption& option, const std::string& what) {
  option.given = cmd.add_option(
      "--results-doc,--results,--results-md", option.path,
      "markdown file whose " + what +
          " section is replaced (default: docs/results.md, when the current directory "
          "has one)");
  cmd.add_flag("--no-results,--no-results-md", option.disabled,
               "do not touch the results markdown");
}

std::optional<std::filesystem::path> results_doc_target(const ResultsDocOption& option) {
  namespace fs = std::filesystem;
  if (option.disabled) return std::nullopt;
  const fs::path path(option.path);
  if (option.given && option.given->count() > 0) {
    if (path.empty() || fs::is_directory(path))
      throw Error("the results document must be a markdown file, not '" + option.path + "'",
                  "--results-doc");
    const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(dir))
      throw Error("the directory of the results document does not exist: " + dir.string(),
                  "--results-doc");
    return path;
  }
  if (fs::is_regular_file(path)) return path;
  std::cerr << "note: no " << path.string()
            << " here, so no results section is written (--results-doc FILE to choose one)\n";
  return std::nullopt;
}

namespace {
// CLI11's PositiveNumber / NonNegativeNumber print their range with DBL_MAX's 309 digits.
CLI::Validator number_check(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(text, x) || !std::isfinite(x))
          return "not a finite number: " + text;
        if (allow_zero ? x >= 0 : x > 0) return {};
        return std::string(allow_zero ? "must be zero or positive" : "must be positive") +
               ", got " + text;
      },
      allow_zero ? "NONNEGATIVE" : "POSITIVE");
}
}  // namespace

CLI::Validator positive_number() { return number_check(false); }
CLI::Validator non_negative_number() { return number_check(true); }

void add_threads_option(CLI::App& cmd, int& threads) {
  cmd.add_option("--threads", threads, "worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
}

void require_output_path(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  if (path.empty()) throw Error("the output file name is empty", option);
  if (fs::is_directory(path)) throw Error("is a directory, not a file: " + path, option);
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir))
    throw Error("output directory does not exist: " + dir.string(), option);
}

void check_json_target(const std::string& json_path, const std::string& option) {
  if (json_path.empty() || json_path == "-") return;
  require_output_path(json_path, option);
}

void emit_json(const nlohmann::json& value, const std::string& json_path) {
  const std::string text = value.dump(2) + "\n";
  if (json_path.empty() || json_path == "-") {
    std::cout << text << std::flush;
  } else {
    write_text_atomically(json_path, text);
  }
}

}  // namespace stereoguide::cli
