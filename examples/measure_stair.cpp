// Measure a stair from one stereo pair: distance, yaw and step height of its first riser.
//   measure_stair rig.yaml left.png right.png
// The rig file needs a ground plane (`stereoguide ground` adds one); docs/stairs.md explains
// the method and what each number means.
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <stereoguide/camera/rig_file.hpp>
#include <stereoguide/core/error.hpp>
#include <stereoguide/stairs/stair_detector.hpp>
#include <stereoguide/version.hpp>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: measure_stair RIG LEFT RIGHT\n";
    return 2;
  }
  try {
    // 1. The calibrated rig: both cameras, their relative pose and the floor plane.
    const stereoguide::StereoRig rig = stereoguide::read_rig_file(argv[1]);
    // 2. The images, BGR as OpenCV reads them.
    const cv::Mat left = cv::imread(argv[2], cv::IMREAD_COLOR);
    const cv::Mat right = cv::imread(argv[3], cv::IMREAD_COLOR);
    if (left.empty() || right.empty()) {
      std::cerr << "cannot read the images\n";
      return 1;
    }
    // 3. Options are a plain struct: change only what differs from the defaults (a green stair).
    stereoguide::stairs::StairOptions options;
    options.require_off_plane = true;
    const auto stair = stereoguide::stairs::detect_stairs(rig, left, right, options);
    // 4. No stair in view is an answer, not an error: `found` says which, `reason` says why.
    if (!stair.found) {
      std::cout << "no stair: " << stair.reason << "\n";
      return 0;
    }
    const auto& m = stair.combined;  // the floor-constraint and triangulated estimates, combined
    std::cout << "stereoguide " << stereoguide::kVersion << "\n"
              << "distance_m " << m.distance_m << " ± " << stair.uncertainty.distance_m << "\n"
              << "yaw_deg " << m.yaw_deg << " ± " << stair.uncertainty.yaw_deg << "\n";
    if (m.step_height_m) std::cout << "step_height_m " << *m.step_height_m << "\n";
    return 0;
  } catch (const stereoguide::Error& e) {
    // Bad files and arguments throw one type that names the problem and where it is.
    std::cerr << "error: " << e.problem() << " (" << e.where() << ")\n";
    return 1;
  }
}
