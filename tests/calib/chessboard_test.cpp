// Chessboard detection on stereo sets: board parsing, file pairing order, and the left/right corner
// order of boards that findChessboardCorners can order either way (black-box findings of session
// 4).
#include "stereoguide/calib/chessboard.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "stereoguide/calib/stereo_calibration.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "support/test_support.hpp"

namespace stereoguide::calib {
namespace {

namespace fs = std::filesystem;

TEST(ParseBoard, HugeCountIsAClearError) {
  // Was a bare "error: stoi" (std::out_of_range escaping to the CLI).
  try {
    parse_board("99999999999x6", 0.025);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("below 1000"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--board"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_board("11x8", 0.02).corner_count(), 88);
}

// A board from outside (the Python binding's board=(cols, rows), square_m) names what is wrong.
TEST(ParseBoard, ValidateBoardNamesTheBadArgument) {
  auto where = [](const BoardSpec& b) -> std::string {
    try {
      validate_board(b, "board", "square");
    } catch (const Error& e) {
      return e.where();
    }
    return "valid";
  };
  EXPECT_EQ(where({.cols = 9, .rows = 6, .square_m = 0.025}), "valid");
  EXPECT_EQ(where({.cols = 1, .rows = 6, .square_m = 0.025}), "board");
  EXPECT_EQ(where({.cols = 9, .rows = 1000, .square_m = 0.025}), "board");
  EXPECT_EQ(where({.cols = 9, .rows = 6, .square_m = 0}), "square");
  EXPECT_EQ(where({.cols = 9, .rows = 6, .square_m = std::nan("")}), "square");
}

TEST(ImageGlob, NaturalOrderPairsUnpaddedWithPaddedNumbers) {
  // left1..left12 against right01..right12: a plain string sort put left10 second and paired it
  // with right02 (a silently mismatched pair).
  stereoguide::testing::ScratchDir dir;
  for (int i = 1; i <= 12; ++i) {
    std::string l = "left", r = "right";
    l += std::to_string(i);
    l += ".png";
    r += i < 10 ? "0" : "";
    r += std::to_string(i);
    r += ".png";
    std::ofstream(dir / l) << "x";
    std::ofstream(dir / r) << "x";
  }
  const auto left = expand_image_glob((dir / "left*.png").string(), "--left");
  const auto right = expand_image_glob((dir / "right*.png").string(), "--right");
  ASSERT_EQ(left.size(), 12u);
  ASSERT_EQ(right.size(), 12u);
  for (size_t i = 0; i < left.size(); ++i) {
    const std::string l = left[i].stem().string(), r = right[i].stem().string();
    EXPECT_EQ(std::stoi(l.substr(4)), std::stoi(r.substr(5))) << l << " paired with " << r;
  }
}

std::vector<cv::Point2f> grid(const BoardSpec& b, cv::Point2f origin, float step, float angle_rad) {
  std::vector<cv::Point2f> q;
  const float c = std::cos(angle_rad), s = std::sin(angle_rad);
  for (int r = 0; r < b.rows; ++r)
    for (int k = 0; k < b.cols; ++k)
      q.emplace_back(origin.x + step * (c * static_cast<float>(k) - s * static_cast<float>(r)),
                     origin.y + step * (s * static_cast<float>(k) + c * static_cast<float>(r)));
  return q;
}

TEST(AlignCornerOrder, UndoesA180DegreeTurnAndKeepsAConsistentOrder) {
  const BoardSpec b{7, 5, 0.03};
  const auto q_left = grid(b, {300, 100}, 30, 1.5f);
  std::vector<cv::Point2f> shifted = q_left;
  for (auto& p : shifted) p.x -= 42;  // disparity
  auto q_right = shifted;
  std::reverse(q_right.begin(), q_right.end());
  align_corner_order(q_left, q_right, b);
  for (size_t k = 0; k < q_left.size(); ++k)
    EXPECT_LT(cv::norm(q_right[k] - shifted[k]), 1e-4) << k;
  auto same = shifted;
  align_corner_order(q_left, same, b);
  for (size_t k = 0; k < q_left.size(); ++k) EXPECT_LT(cv::norm(same[k] - shifted[k]), 1e-4) << k;
}

// Review finding: a 9x6 board changes colour under a 180° turn, so OpenCV's order is already
// consistent; a right camera mounted upside down sees the board turned, with its corners in the
// same board order, and trying the turn there re-ordered every such (correct) pair.
TEST(AlignCornerOrder, LeavesAnAsymmetricBoardFromAnUpsideDownCameraAlone) {
  const BoardSpec b{9, 6, 0.025};
  const auto q_left = grid(b, {200, 150}, 25, 0.3f);
  std::vector<cv::Point2f> q_right(q_left.size());  // rolled 180° about the image centre (320, 240)
  for (size_t k = 0; k < q_left.size(); ++k)
    q_right[k] = cv::Point2f(640, 480) - (q_left[k] - cv::Point2f(30, 1));
  const auto before = q_right;
  align_corner_order(q_left, q_right, b);
  for (size_t k = 0; k < q_left.size(); ++k) EXPECT_EQ(q_right[k], before[k]) << k;
}

TEST(AlignCornerOrder, SquareBoardTurnedBy90Degrees) {
  const BoardSpec b{6, 6, 0.025};
  const auto q_left = grid(b, {200, 150}, 25, 0.3f);
  // The right detector started at another corner: its corner (r, c) is the left's (C-1-c, r).
  std::vector<cv::Point2f> q_right(q_left.size());
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c)
      q_right[static_cast<size_t>(r * 6 + c)] =
          q_left[static_cast<size_t>((5 - c) * 6 + r)] - cv::Point2f(30, 1);
  align_corner_order(q_left, q_right, b);
  for (size_t k = 0; k < q_left.size(); ++k)
    EXPECT_LT(cv::norm(q_right[k] - (q_left[k] - cv::Point2f(30, 1))), 1e-4);
}

// A 7x5 board (8x6 squares: the same pattern after a 180° turn) turned near 90° in front of a
// slightly verging rig (these are the poses of a rendered set, `sym75`, where it happened):
// findChessboardCorners orders the left and right images of some pairs differently. Before
// align_corner_order, `stereoguide calibrate` on that set gave a 0.0044 m baseline for 0.090 m
// (stereo RMS 29 px) with exit 0. Each detected pair must name the same board corner k in both
// views, and the calibration must find the baseline.
TEST(StereoCorners, SymmetricBoardTurned90DegreesHasTheSameCornerOrderInBothViews) {
  StereoRig rig;
  const double f = 600;
  rig.left.fx = f;
  rig.left.fy = f * 1.001;
  rig.left.cx = 322.8;
  rig.left.cy = 237.4;
  rig.left.dist = {-0.05, 0.01, 0, 0, 0, 0, 0, 0};
  rig.right.fx = f * 1.01;
  rig.right.fy = f * 1.011;
  rig.right.cx = 317.8;
  rig.right.cy = 241.4;
  rig.right.dist = {-0.0475, 0.01, 0, 0, 0, 0, 0, 0};
  for (BrownCamera* c : {&rig.left, &rig.right}) {
    c->width = 640;
    c->height = 480;
  }
  rig.T_right_left = Eigen::Isometry3d::Identity();
  rig.T_right_left.linear() =
      Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  rig.T_right_left.translation() = Eigen::Vector3d(-0.09, 0.002, 0.001);
  Eigen::Isometry3d T_world_left = Eigen::Isometry3d::Identity();  // world x forward, z up
  T_world_left.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T_world_left.translation() = Eigen::Vector3d(0, 0, 1);
  const BoardSpec board{7, 5, 0.025};
  // Board position (m) and rpy (deg) in the world, as in the scene files.
  const double poses[][2][3] = {
      {{0.323311, -0.055857, 1.077119}, {8.0191, 68.5366, -13.8223}},
      {{0.441159, 0.021101, 1.085040}, {-58.5803, 87.1133, -40.1278}},
      {{0.470530, -0.041271, 1.026402}, {176.1900, 66.1825, -163.4521}},
      {{0.480581, -0.087110, 1.048593}, {162.2794, 82.5967, -175.7378}},
      {{0.392910, -0.071888, 1.040165}, {4.7593, 66.3769, 12.0527}},
      {{0.502748, -0.068086, 1.085445}, {-178.7306, 80.7173, -158.0005}},
      {{0.411632, -0.115421, 1.125719}, {-19.7615, 82.4331, -4.0230}},
      {{0.439776, -0.048545, 1.023954}, {-169.5819, 70.3787, -148.8853}},
      {{0.421559, -0.105015, 1.067823}, {-168.7707, 81.3739, -162.1283}},
      {{0.504197, -0.137865, 1.127046}, {169.5118, 77.7125, -171.0848}},
  };
  stereoguide::testing::ScratchDir dir;
  std::vector<fs::path> left, right;
  std::vector<Eigen::Isometry3d> T_left_board;
  sim::RenderOptions options;
  options.supersample = 1;
  options.blur_sigma_px = 0.7;
  options.noise_sigma = 1.0;
  int view = 0;
  for (const auto& pose : poses) {
    sim::Scene scene;
    scene.floor.enabled = false;
    scene.background_rgb = {0.5, 0.5, 0.5};
    sim::Chessboard cb;
    cb.cols = board.cols;
    cb.rows = board.rows;
    cb.square_m = board.square_m;
    const double d = M_PI / 180;
    cb.T_world_board = Eigen::Isometry3d::Identity();
    cb.T_world_board.linear() = (Eigen::AngleAxisd(pose[1][2] * d, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pose[1][1] * d, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(pose[1][0] * d, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
    cb.T_world_board.translation() = Eigen::Vector3d(pose[0][0], pose[0][1], pose[0][2]);
    scene.chessboards.push_back(cb);
    options.seed = static_cast<std::uint64_t>(view);
    const auto images = sim::render_stereo(scene, rig, T_world_left, options);
    std::string id = std::to_string(view++);
    left.push_back(dir / ("L" + id + ".png"));
    right.push_back(dir / ("R" + id + ".png"));
    cv::imwrite(left.back().string(), images.left);
    cv::imwrite(right.back().string(), images.right);
    T_left_board.push_back(T_world_left.inverse() * cb.T_world_board);
  }
  const auto set = detect_stereo_corners(left, right, board, 3);
  ASSERT_GE(set.pairs.size(), 8u);
  const auto obj = board.object_points();
  for (const auto& pair : set.pairs) {
    const size_t v =
        static_cast<size_t>(std::stoi(fs::path(pair.left_name).stem().string().substr(1)));
    // Which board corner is detected corner 0 in each view: the truth projection nearest to it.
    auto first_corner = [&](const std::vector<cv::Point2f>& q, const BrownCamera& cam,
                            const Eigen::Isometry3d& T_cam_board) {
      size_t best = 0;
      double best_d = 1e18;
      for (size_t k = 0; k < obj.size(); ++k) {
        const Eigen::Vector2d px =
            cam.project(T_cam_board * Eigen::Vector3d(obj[k].x, obj[k].y, obj[k].z));
        const double dist = (px - Eigen::Vector2d(q[0].x, q[0].y)).norm();
        if (dist < best_d) {
          best_d = dist;
          best = k;
        }
      }
      EXPECT_LT(best_d, 1.0);
      return best;
    };
    EXPECT_EQ(first_corner(pair.q_left, rig.left, T_left_board[v]),
              first_corner(pair.q_right, rig.right, rig.T_right_left * T_left_board[v]))
        << pair.left_name;
  }
  const auto cal = calibrate_stereo(set, board, CalibrationMethod::opencv);
  EXPECT_LT(cal.rms_stereo_px, 1.0);
  EXPECT_NEAR(cal.rig.baseline_m(), 0.09004, 0.002);
}

}  // namespace
}  // namespace stereoguide::calib
