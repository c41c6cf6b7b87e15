// The EKF's pass limit (black-box finding of session 4): with a strongly distorted, short-focal
// rig the filter needs 20–30 passes from Zhang's distortion-free start; the old limit of 12 stopped
// it early, silently (left cx 2.8 px off on a rendered set where OpenCV was 0.3 px off).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "calib/synthetic_views.hpp"
#include "stereoguide/calib/stereo_calibration.hpp"

namespace stereoguide::calib {
namespace {

StereoRig wide_angle_rig() {
  StereoRig rig = stereoguide::testing::strong_distortion_rig();
  for (BrownCamera* c : {&rig.left, &rig.right}) {
    c->fx *= 420.0 / 620;
    c->fy *= 420.0 / 620;
  }
  rig.left.dist = {-0.35, 0.15, 0, 0, -0.03, 0, 0, 0};
  rig.right.dist = {-0.33, 0.14, 0, 0, -0.03, 0, 0, 0};
  return rig;
}

TEST(EkfConvergence, RunsUntilSettledAndSaysSo) {
  const StereoRig truth = wide_angle_rig();
  const BoardSpec board{9, 6, 0.03};
  const auto corners = stereoguide::testing::synthetic_corners(truth, board, 13, 0.05, 11);
  const auto cal = calibrate_stereo(corners, board, CalibrationMethod::ekf);
  const auto ocv = calibrate_stereo(corners, board, CalibrationMethod::opencv);
  std::printf(
      "[calib-result] wide-angle ekf: cx %.3f (%.3f, opencv %.3f) cy %.3f (%.3f) passes %d "
      "converged %d\n",
      cal.rig.left.cx, truth.left.cx, ocv.rig.left.cx, cal.rig.left.cy, truth.left.cy,
      cal.ekf_passes, cal.ekf_converged ? 1 : 0);
  EXPECT_TRUE(cal.ekf_converged);
  for (int c = 0; c < 2; ++c) {
    const BrownCamera& est = c == 0 ? cal.rig.left : cal.rig.right;
    const BrownCamera& tru = c == 0 ? truth.left : truth.right;
    EXPECT_NEAR(est.cx, tru.cx, 0.5) << c;
    EXPECT_NEAR(est.cy, tru.cy, 0.5) << c;
    EXPECT_NEAR(est.fx, tru.fx, 0.001 * tru.fx) << c;
  }
  EXPECT_NEAR(cal.rms_stereo_px, ocv.rms_stereo_px, 0.01 * ocv.rms_stereo_px);

  // With too few passes allowed the result says it has not settled (the CLI warns).
  EkfOptions few;
  few.passes = 3;
  EXPECT_FALSE(calibrate_stereo(corners, board, CalibrationMethod::ekf, few).ekf_converged);
}

}  // namespace
}  // namespace stereoguide::calib
