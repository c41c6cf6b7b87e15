// stereoguide: stereo-vision guidance of robots. Subcommands are in cmd_*.cpp.
#include <iostream>
#include <opencv2/core.hpp>

#include "commands.hpp"
#include "stereoguide/core/error.hpp"

namespace {
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;
}  // namespace

int main(int argc, char** argv) {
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
  add_rig_command(app);
  add_calibrate_command(app);
  add_calibrate_arm_command(app);
  add_ground_command(app);
  add_stairs_command(app);
  add_obstacles_command(app);
  add_ball_command(app);
  add_sim_command(app);
  add_demo_command(app);

  try {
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
