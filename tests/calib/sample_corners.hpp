#pragma once
// OpenCV's stereo sample set (tests/data/opencv-samples, 13 pairs, 9x6), corners detected once per
// test process (detection is the slow part).
#include <vector>

#include "stereoguide/calib/chessboard.hpp"
#include "support/test_support.hpp"

namespace stereoguide::testing {

inline const calib::BoardSpec& sample_board() {
  static const calib::BoardSpec board{9, 6, 0.025};
  return board;
}

inline const calib::StereoCornerSet& sample_corners() {
  static const calib::StereoCornerSet set = [] {
    const auto dir = data_path("opencv-samples");
    const auto left = calib::expand_image_glob((dir / "left*.jpg").string(), "left");
    const auto right = calib::expand_image_glob((dir / "right*.jpg").string(), "right");
    // OpenCV's stereo_calib refinement window, so the numbers are comparable with OpenCV's own.
    return calib::detect_stereo_corners(left, right, sample_board(), 3, calib::SubpixWindow::fixed);
  }();
  return set;
}

}  // namespace stereoguide::testing
