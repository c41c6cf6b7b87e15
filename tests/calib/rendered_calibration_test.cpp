// Stereo calibration on RENDERED chessboards (issue 3, "Accuracy on synthetic data with known
// truth"): the simulator renders the board views through a strongly distorted rig, the real corner
// detection (detect_chessboard: findChessboardCorners + cornerSubPix, adaptive window) finds the
// corners, and both methods must recover the rig within the issue's tolerances: focal lengths 0.3
// %, principal point 1 px, k1 0.01, baseline 0.5 %. Unlike EkfSynthetic (exact projections +
// Gaussian noise) the corner errors here are those of a real detector on anti-aliased, blurred,
// noisy images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "stereoguide/calib/stereo_calibration.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/renderer.hpp"

namespace stereoguide::calib {
namespace {

// The humanoid head rig with strong barrel distortion (corners near the border move by > 10 px).
StereoRig strongly_distorted_head_rig() {
  StereoRig rig = sim::humanoid_head_rig();
  rig.left.dist = {-0.32, 0.12, 0.0, 0.0, -0.02, 0, 0, 0};
  rig.right.dist = {-0.30, 0.10, 0.0, 0.0, -0.01, 0, 0, 0};
  return rig;
}

StereoCornerSet detect_rendered_views(const StereoRig& rig, const BoardSpec& board, int views) {
  sim::Chessboard chessboard;
  chessboard.cols = board.cols;
  chessboard.rows = board.rows;
  chessboard.square_m = board.square_m;
  sim::RenderOptions options;
  options.supersample = 2;
  options.blur_sigma_px = 0.8;  // a lens's point spread
  options.noise_sigma = 1.0;    // grey levels
  StereoCornerSet set;
  set.image_size = rig.image_size();
  int index = 0;
  for (const auto& view : sim::default_chessboard_views(chessboard, views)) {
    options.seed = static_cast<std::uint64_t>(2 * index);
    const auto images = sim::render_stereo(view.scene, rig, view.T_world_left, options);
    cv::Mat gl, gr;
    cv::cvtColor(images.left, gl, cv::COLOR_BGR2GRAY);
    cv::cvtColor(images.right, gr, cv::COLOR_BGR2GRAY);
    // 16–27 px squares: the fixed 11 px half-window of OpenCV's sample would reach the
    // neighbouring corners (calibration RMS 1.4 px instead of 0.07 px).
    auto ql = detect_chessboard(gl, board, SubpixWindow::adaptive);
    auto qr = detect_chessboard(gr, board, SubpixWindow::adaptive);
    const std::string name = "view" + std::to_string(index++);
    if (ql && qr) {
      set.pairs.push_back({name + "_left", name + "_right", std::move(*ql), std::move(*qr)});
    } else {
      set.skipped.push_back({name + "_left", name + "_right", "board not found"});
    }
  }
  return set;
}

TEST(RenderedCalibration, StrongDistortionMeetsIssueTolerances) {
  const StereoRig truth = strongly_distorted_head_rig();
  const BoardSpec board{9, 6, 0.025};
  const StereoCornerSet corners = detect_rendered_views(truth, board, 24);
  ASSERT_GE(corners.pairs.size(), 22u) << "the detector must find the board in most rendered views";
  for (const auto method : {CalibrationMethod::opencv, CalibrationMethod::ekf}) {
    const auto cal = calibrate_stereo(corners, board, method);
    const char* name = method == CalibrationMethod::ekf ? "ekf" : "opencv";
    for (int c = 0; c < 2; ++c) {
      const BrownCamera& est = c == 0 ? cal.rig.left : cal.rig.right;
      const BrownCamera& tru = c == 0 ? truth.left : truth.right;
      EXPECT_NEAR(est.fx, tru.fx, 0.003 * tru.fx) << name << " camera " << c;
      EXPECT_NEAR(est.fy, tru.fy, 0.003 * tru.fy) << name << " camera " << c;
      EXPECT_NEAR(est.cx, tru.cx, 1.0) << name << " camera " << c;
      EXPECT_NEAR(est.cy, tru.cy, 1.0) << name << " camera " << c;
      EXPECT_NEAR(est.dist[0], tru.dist[0], 0.01) << name << " camera " << c;
      std::printf(
          "[calib-result] rendered %s cam %d: fx %.3f (%.3f) fy %.3f (%.3f) cx %.3f (%.3f) cy %.3f "
          "(%.3f) "
          "k1 %.5f (%.5f) rms %.4f px\n",
          name, c, est.fx, tru.fx, est.fy, tru.fy, est.cx, tru.cx, est.cy, tru.cy, est.dist[0],
          tru.dist[0], c == 0 ? cal.left.rms_px : cal.right.rms_px);
    }
    EXPECT_NEAR(cal.rig.baseline_m(), truth.baseline_m(), 0.005 * truth.baseline_m()) << name;
    const double angle_deg =
        Eigen::AngleAxisd(cal.rig.T_right_left.linear() * truth.T_right_left.linear().transpose())
            .angle() *
        180 / M_PI;
    EXPECT_LT(angle_deg, 0.2) << name;
    EXPECT_LT(cal.rms_stereo_px, 0.3) << name;
    std::printf(
        "[calib-result] rendered %s: %zu pairs, baseline %.6f m (%.6f, %+.3f %%), rotation error "
        "%.4f deg, "
        "rms stereo %.4f px\n",
        name, corners.pairs.size(), cal.rig.baseline_m(), truth.baseline_m(),
        100 * (cal.rig.baseline_m() / truth.baseline_m() - 1), angle_deg, cal.rms_stereo_px);
  }
}

// Twelve views at the default rig with OpenCV's fixed 11 px refinement window: the window reaches
// neighbouring corners on these small boards (≈ 1.4 px RMS), and the EKF's stereo pass can diverge
// far enough to put board points behind a camera. That must end in an Error that says so (the CLI
// prints it and writes no rig), never in an abort or a silently wrong rig.
TEST(RenderedCalibration, BadCornersEndInAClearErrorOrAnHonestResult) {
  const StereoRig truth = sim::humanoid_head_rig();
  const BoardSpec board{9, 6, 0.025};
  StereoCornerSet set;
  set.image_size = truth.image_size();
  int index = 0;
  for (const auto& view : sim::default_chessboard_views(sim::Chessboard{}, 12)) {
    const auto images = sim::render_stereo(view.scene, truth, view.T_world_left,
                                           sim::default_render_options(1 + 17 * index));
    cv::Mat gl, gr;
    cv::cvtColor(images.left, gl, cv::COLOR_BGR2GRAY);
    cv::cvtColor(images.right, gr, cv::COLOR_BGR2GRAY);
    auto ql = detect_chessboard(gl, board, SubpixWindow::fixed);
    auto qr = detect_chessboard(gr, board, SubpixWindow::fixed);
    const std::string name = "view" + std::to_string(index++);
    if (ql && qr)
      set.pairs.push_back({name + "_left", name + "_right", std::move(*ql), std::move(*qr)});
  }
  ASSERT_GE(set.pairs.size(), 10u);
  try {
    const auto cal = calibrate_stereo(set, board, CalibrationMethod::ekf);
    EXPECT_TRUE(std::isfinite(cal.rms_stereo_px));
    EXPECT_LT(cal.rms_stereo_px, 5.0);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stereoguide::calib
