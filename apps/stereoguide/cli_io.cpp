#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>

#include "commands.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/usage_error.hpp"

namespace stereoguide::cli {

void add_all_commands(CLI::App& app) {
  add_rig_command(app);
  add_rectify_command(app);
  add_calibrate_command(app);
  add_calibrate_arm_command(app);
  add_ground_command(app);
  add_stairs_command(app);
  add_obstacles_command(app);
  add_ball_command(app);
  add_sim_command(app);
  add_demo_command(app);
  harden_numeric_options(app);
}

void not_yet_available(const std::string& command) {
  throw NotYetAvailable{"`stereoguide " + command + "` is not yet available"};
}

void add_results_doc_options(CLI::App& cmd, ResultsDocOption& option, const std::string& what) {
  option.given = cmd.add_option("--results-doc,--results,--results-md", option.path,
                                "markdown file whose " + what +
                                    " section is replaced, with its figures in results/ beside "
                                    "it (nothing is written without this option)");
  cmd.add_flag("--no-results,--no-results-md", option.disabled,
               "write no results markdown even if --results-doc is given");
}

std::optional<std::filesystem::path> results_doc_target(const ResultsDocOption& option) {
  namespace fs = std::filesystem;
  if (option.disabled || !option.given || option.given->count() == 0) return std::nullopt;
  const fs::path path(option.path);
  if (path.empty() || fs::is_directory(path))
    throw Error("the results document must be a markdown file, not '" + option.path + "'",
                "--results-doc");
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(dir))
    throw Error("the directory of the results document does not exist: " + dir.string(),
                "--results-doc");
  return path;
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

CLI::Validator number_in_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(text, x) || !std::isfinite(x))
          return "not a finite number: " + text;
        if (x >= lo && x <= hi) return {};
        std::ostringstream what;
        what << "must be in [" << lo << ", " << hi << "], got " << text;
        return what.str();
      },
      "RANGE");
}

namespace {

// What CLI11 would otherwise accept: strtoull reads "-1" as 2^64 − 1 and clamps
// 18446744073709551616 to it; base 0 reads 010 as 8 and 0x10 as 16. A count or a seed is written
// in decimal, without a leading zero; its value must fit 64 bits before any narrowing.
std::string integer_text_problem(const std::string& text, bool allow_negative) {
  std::string_view digits = text;
  const bool negative = !digits.empty() && digits.front() == '-';
  if (negative) digits.remove_prefix(1);
  const bool decimal = !digits.empty() && std::all_of(digits.begin(), digits.end(),
                                                      [](char c) { return c >= '0' && c <= '9'; });
  const std::string kind = allow_negative ? "an integer" : "a non-negative integer";
  if (!decimal || (negative && !allow_negative))
    return "must be " + kind + " (decimal digits), got '" + text + "'";
  if (digits.size() > 1 && digits.front() == '0')
    return "must be written without a leading zero, got '" + text + "'";
  std::uint64_t magnitude = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), magnitude);
  const std::uint64_t limit =
      allow_negative ? (negative ? std::uint64_t{1} << 63 : (std::uint64_t{1} << 63) - 1)
                     : std::numeric_limits<std::uint64_t>::max();
  if (ec != std::errc() || end != digits.data() + digits.size() || magnitude > limit)
    return "out of range (" + std::string(allow_negative ? "64-bit signed" : "64-bit unsigned") +
           "): '" + text + "'";
  return {};
}

std::string float_text_problem(const std::string& text) {
  if (text.empty()) return "must be a number, got ''";
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return "must be a number, got '" + text + "'";
  if (!std::isfinite(x)) return "must be a finite number, got '" + text + "'";
  if (text.find_first_of("xX") != std::string::npos)
    return "must be a decimal number, got '" + text + "'";
  return {};
}

void harden(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    const std::string type = option->get_type_name();
    const std::string base = type.substr(0, type.find(':'));
    if (base == "INT" || base == "UINT") {
      const bool signed_type = base == "INT";
      option->check(CLI::Validator(
          [signed_type](std::string& text) { return integer_text_problem(text, signed_type); },
          ""));
    } else if (base == "FLOAT") {
      option->check(CLI::Validator([](std::string& text) { return float_text_problem(text); }, ""));
    }
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) harden(*sub);
}

void collect_list_options(const CLI::App& app, std::set<std::string>& names) {
  for (const CLI::Option* option : app.get_options())
    if (option->get_delimiter() != '\0')
      for (const std::string& name : option->get_lnames()) names.insert("--" + name);
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    collect_list_options(*sub, names);
}

}  // namespace

void harden_numeric_options(CLI::App& app) { harden(app); }

void check_list_arguments(const CLI::App& app, int argc, const char* const* argv) {
  std::set<std::string> names;
  collect_list_options(app, names);
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i], value;
    const auto eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    } else if (i + 1 < argc) {
      value = argv[i + 1];
    }
    if (!names.count(arg)) continue;
    // CLI11 drops empty items of a comma-separated list without a word: 0.1,,0.2 is two speeds.
    if (value.empty() || value.front() == ',' || value.back() == ',' ||
        value.find(",,") != std::string::npos)
      throw UsageError("empty item in the comma-separated list '" + value + "'", arg);
  }
}

void add_threads_option(CLI::App& cmd, int& threads) {
  cmd.add_option("--threads", threads, "worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
}

}  // namespace stereoguide::cli
