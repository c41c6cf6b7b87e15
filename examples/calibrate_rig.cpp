// Calibrate a stereo rig from chessboard pairs and write the rig file.
//   calibrate_rig 'left*.jpg' 'right*.jpg' rig.yaml [ekf]
// The board: 9 × 6 inner corners, 25 mm squares (OpenCV's sample set). docs/calibration.md
// compares the two methods.
#include <iostream>
#include <stereoguide/calib/chessboard.hpp>
#include <stereoguide/calib/stereo_calibration.hpp>
#include <stereoguide/camera/rig_file.hpp>
#include <stereoguide/core/error.hpp>
#include <string>

namespace calib = stereoguide::calib;

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::cerr << "usage: calibrate_rig LEFT_GLOB RIGHT_GLOB OUT.yaml [opencv|ekf]\n";
    return 2;
  }
  try {
    const calib::BoardSpec board{.cols = 9, .rows = 6, .square_m = 0.025};
    // Globs are expanded in natural order (left2 before left10) and paired in that order.
    const auto left = calib::expand_image_glob(argv[1], "left images");
    const auto right = calib::expand_image_glob(argv[2], "right images");
    // 1. Corners: pairs where either image lacks the board are skipped, with the reason.
    const calib::StereoCornerSet corners = calib::detect_stereo_corners(left, right, board);
    for (const auto& s : corners.skipped)
      std::cerr << "skipped " << s.left_name << ": " << s.reason << "\n";
    // 2. Calibration: OpenCV's recipe, or the paper's EKF.
    const auto method = calib::parse_calibration_method(argc == 5 ? argv[4] : "opencv", "method");
    const calib::StereoCalibration cal = calib::calibrate_stereo(corners, board, method);
    // 3. A set that does not fit one rig (swapped pairs, a moved camera) is refused, not saved.
    if (const auto why = calib::stereo_inconsistency(cal)) {
      std::cerr << "not one rig: " << *why << "\n";
      return 1;
    }
    stereoguide::write_rig_file(argv[3], cal.rig);  // atomic: a failed write leaves no file
    std::cout << corners.pairs.size() << " pairs, stereo RMS " << cal.rms_stereo_px
              << " px, baseline " << cal.rig.baseline_m() << " m -> " << argv[3] << "\n";
    return 0;
  } catch (const stereoguide::Error& e) {
    std::cerr << "error: " << e.problem() << " (" << e.where() << ")\n";
    return 1;
  }
}
