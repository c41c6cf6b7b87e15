// The command line (apps/stereoguide): every command registered as the CLI does, so that the
// parser, every option's conversion and check, and the list check run on any argument vector (one
// argument per line of the input) without running a command: the root's parse-complete callback,
// which CLI11 runs after every option's check and before any subcommand's callback, stops there.
// (Replacing the commands' callbacks instead frees the options their checks write into: a
// use-after-free of the harness's own making.) Expected outcomes: parsed, a CLI11 parse error, or
// a stereoguide::Error.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "commands.hpp"
#include "stereoguide/core/error.hpp"

namespace {
struct ParsedWithoutRunning {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"stereoguide"};
  std::string current;
  for (std::size_t i = 0; i < size && args.size() < 64; ++i) {
    if (data[i] == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current.push_back(static_cast<char>(data[i]));
    }
  }
  if (!current.empty()) args.push_back(current);
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  CLI::App app{"stereoguide"};
  app.require_subcommand(1);
  app.fallthrough();
  stereoguide::cli::add_all_commands(app);
  app.parse_complete_callback([] { throw ParsedWithoutRunning{}; });
  try {
    stereoguide::cli::check_list_arguments(app, static_cast<int>(argv.size()), argv.data());
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const ParsedWithoutRunning&) {
  } catch (const CLI::Error&) {
  } catch (const stereoguide::Error&) {
  }
  return 0;
}
