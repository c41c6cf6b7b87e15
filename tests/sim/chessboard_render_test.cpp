// Rendered chessboards checked by an independent tool: OpenCV's findChessboardCorners +
// cornerSubPix must find the inner corners within 0.05 px RMS of the projected truth (issue 2),
// with the humanoid head's mild distortion and with strong barrel distortion.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/truth.hpp"

namespace stereoguide::sim {
namespace {

struct CornerResult {
  bool found = false;
  double rms_px = 0;
  double max_px = 0;
};

// Detects the board and compares with the truth in both of OpenCV's possible orderings (it may
// return the corners starting from either end).
CornerResult detect_and_compare(const cv::Mat& bgr, const Chessboard& board,
                                const BrownCamera& camera, const Eigen::Isometry3d& T_world_camera,
                                const Scene& scene) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> corners;
  CornerResult r;
  r.found = cv::findChessboardCorners(gray, cv::Size(board.cols, board.rows), corners,
                                      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!r.found) return r;
  cv::cornerSubPix(gray, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  const auto truth = project_points(scene, camera, T_world_camera, chessboard_corners_world(board));
  double best = 1e300, best_max = 0;
  for (int reversed = 0; reversed < 2; ++reversed) {
    double sum = 0, worst = 0;
    const std::size_t n = corners.size();
    for (std::size_t i = 0; i < n; ++i) {
      const auto& t = truth[reversed ? n - 1 - i : i];
      EXPECT_TRUE(t.visible());
      const double e = (Eigen::Vector2d(corners[i].x, corners[i].y) - *t.q_px).norm();
      sum += e * e;
      worst = std::max(worst, e);
    }
    const double rms = std::sqrt(sum / static_cast<double>(n));
    if (rms < best) {
      best = rms;
      best_max = worst;
    }
  }
  r.rms_px = best;
  r.max_px = best_max;
  return r;
}

RenderOptions corner_options() {
  RenderOptions o;
  o.supersample = 4;
  o.blur_sigma_px = 1.0;  // a real lens's point spread (cornerSubPix wants smooth corners)
  o.noise_sigma = 0.0;
  return o;
}

TEST(ChessboardRender, CornersMatchTruthWithMildDistortion) {
  const StereoRig rig = humanoid_head_rig();
  const auto views = default_chessboard_views(Chessboard{}, 4);
  ASSERT_EQ(views.size(), 4u);
  double sum_sq = 0;
  int count = 0;
  for (const auto& view : views) {
    for (int side = 0; side < 2; ++side) {
      const BrownCamera& camera = side == 0 ? rig.left : rig.right;
      const Eigen::Isometry3d T =
          side == 0 ? view.T_world_left : view.T_world_left * rig.T_left_right();
      const cv::Mat image = render_view(view.scene, camera, T, corner_options());
      const auto r = detect_and_compare(image, view.scene.chessboards[0], camera, T, view.scene);
      ASSERT_TRUE(r.found);
      std::cerr << "view corner RMS " << r.rms_px << " px, max " << r.max_px << " px\n";
      EXPECT_LE(r.rms_px, 0.05);
      sum_sq += r.rms_px * r.rms_px;
      ++count;
    }
  }
  std::cerr << "[sim-result] mild distortion: corner RMS over " << count << " images "
            << std::sqrt(sum_sq / count) << " px\n";
}

TEST(ChessboardRender, CornersMatchTruthWithStrongDistortion) {
  // Strong barrel distortion (k1 = −0.32, k2 = 0.12, p1, p2 ≠ 0): straight board edges bow by
  // several pixels near the image border; the renderer must bend them exactly as the model.
  BrownCamera camera = humanoid_head_rig().left;
  camera.dist = {-0.32, 0.12, 0.001, -0.0015, -0.02, 0, 0, 0};
  Chessboard board;
  Scene scene;
  scene.floor.enabled = false;
  scene.background_rgb = Eigen::Vector3d(0.5, 0.5, 0.5);
  scene.lighting.ambient = 0.75;
  scene.lighting.diffuse = 0.25;
  const Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d center_board((board.cols - 1) * board.square_m / 2,
                                     (board.rows - 1) * board.square_m / 2, 0);
  double sum_sq = 0, bow_px = 0;
  int count = 0;
  for (const auto& [tilt_deg, x_m, z_m] :
       {std::tuple{0.0, -0.08, 0.42}, std::tuple{25.0, 0.07, 0.5}, std::tuple{-20.0, 0.0, 0.38}}) {
    Eigen::Isometry3d T_cam_board = Eigen::Isometry3d::Identity();
    T_cam_board.linear() = (Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()))
                               .toRotationMatrix();
    T_cam_board.translation() =
        Eigen::Vector3d(x_m, 0.02, z_m) - T_cam_board.linear() * center_board;
    scene.chessboards = {board};
    scene.chessboards[0].T_world_board = T_world_camera * T_cam_board;
    // How far the distortion moves the corners from where a pinhole would put them.
    for (const auto& p : chessboard_corners_world(scene.chessboards[0])) {
      const Eigen::Vector3d pc = T_world_camera.inverse() * p;
      bow_px =
          std::max(bow_px, (camera.project(pc) - camera.without_distortion().project(pc)).norm());
    }
    const cv::Mat image = render_view(scene, camera, T_world_camera, corner_options());
    const auto r = detect_and_compare(image, scene.chessboards[0], camera, T_world_camera, scene);
    ASSERT_TRUE(r.found) << "tilt " << tilt_deg;
    std::cerr << "strong distortion view corner RMS " << r.rms_px << " px, max " << r.max_px
              << " px\n";
    EXPECT_LE(r.rms_px, 0.05);
    sum_sq += r.rms_px * r.rms_px;
    ++count;
  }
  EXPECT_GT(bow_px, 10.0) << "the test distortion must be strong";
  std::cerr << "[sim-result] strong distortion (corners moved up to " << bow_px
            << " px by the lens): corner RMS " << std::sqrt(sum_sq / count) << " px\n";
}

}  // namespace
}  // namespace stereoguide::sim
