// stereoguide: stereo-vision guidance of robots. Subcommands are in cmd_*.cpp.
#include <csignal>
#include <iostream>
#include <opencv2/core.hpp>

#include "commands.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"
#include "stereoguide/core/usage_error.hpp"

namespace {
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;
}  // namespace

namespace {
int run(int argc, char** argv);
}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) makes write() fail with EFBIG, reported like a full disk,
  // instead of killing the process half-way through a file.
  std::signal(SIGXFSZ, SIG_IGN);
  int code = run(argc, argv);
  // What a command printed must have reached stdout: `stereoguide rig … > /dev/full` is a failure.
  try {
    stereoguide::flush_standard_output();
  } catch (const stereoguide::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    if (code == 0) code = kExitRuntime;
  }
  return code;
}

namespace {
int run(int argc, char** argv) {
  CLI::App app{
      "stereoguide — stereo-vision guidance of robots: calibrate a stereo head, measure stairs,\n"
      "obstacles and a moving ball, close hand-eye loops, and simulate it all with exact truth.\n"
      "Units are SI (metres, radians unless a name says _deg/_mm). JSON goes to stdout unless\n"
      "--json FILE is given; logs and progress go to stderr."};
  app.set_version_flag("--version",
                       std::string("stereoguide ") + SG_VERSION + " (OpenCV " + CV_VERSION + ")");
  app.require_subcommand(1);
  app.fallthrough();

  using namespace stereoguide::cli;
  add_all_commands(app);

  try {
    check_list_arguments(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\n(run with --help for usage)\n";
    return kExitUsage;
  } catch (const stereoguide::UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const NotYetAvailable& e) {
    std::cerr << "error: " << e.what << "\n";
    return kExitUsage;
  } catch (const stereoguide::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRuntime;
  } catch (const cv::Exception& e) {
    std::cerr << "error: OpenCV: " << e.what() << "\n";
    return kExitRuntime;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRuntime;
  }
  return 0;
}
}  // namespace
