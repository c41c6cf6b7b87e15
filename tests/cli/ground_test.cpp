// `stereoguide ground` contract: kinematic mode writes ground_plane into the rig; a rendered board
// on the floor gives the exact plane; the stereo-only floor fit notices a bumped camera; bad input
// → exit 1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

// A rig file by hand (DESIGN.md keys), independent of the library's writer.
void write_rig(const fs::path& p) {
  cv::FileStorage f(p.string(), cv::FileStorage::WRITE);
  f << "image_width" << 640 << "image_height" << 480;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 536, 0, 320, 0, 536, 240, 0, 0, 1);
  f << "M1" << K << "D1" << cv::Mat::zeros(1, 5, CV_64F) << "M2" << K << "D2"
    << cv::Mat::zeros(1, 5, CV_64F);
  f << "R" << cv::Mat::eye(3, 3, CV_64F) << "T" << (cv::Mat_<double>(3, 1) << -0.12, 0, 0);
}

TEST(GroundCli, KinematicModeWritesGroundPlane) {
  ScratchDir dir;
  write_rig(dir / "rig.yaml");
  const auto out = dir / "out.yaml";
  const auto r = run_cli({"ground", "--rig", (dir / "rig.yaml").string(), "--height", "1.2",
                          "--pitch-deg", "30", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["camera_height_m"].get<double>(), 1.2, 1e-12);
  cv::FileStorage f(out.string(), cv::FileStorage::READ);
  ASSERT_TRUE(f.isOpened());
  cv::Mat g, M1;
  f["ground_plane"] >> g;
  f["M1"] >> M1;
  ASSERT_EQ(g.total(), 4u);
  EXPECT_NEAR(g.at<double>(3), 1.2, 1e-9);
  // n = Rᵀ e_z for a camera pitched 30° down: (0, −cos 30°, −sin 30°).
  EXPECT_NEAR(g.at<double>(1), -std::cos(30 * M_PI / 180), 1e-9);
  EXPECT_NEAR(M1.at<double>(0, 0), 536, 1e-12);  // other keys unchanged
}

TEST(GroundCli, BadInputIsAnErrorAndWritesNothing) {
  ScratchDir dir;
  write_rig(dir / "rig.yaml");
  const auto out = dir / "out.yaml";
  const std::vector<std::vector<std::string>> cases = {
      {"--height", "-1", "--pitch-deg", "30"},
      {"--height", "1.2"},
      {"--board", "9x6", "--square", "0.025", "--left", (dir / "missing.png").string(), "--right",
       (dir / "missing.png").string()},
  };
  for (const auto& extra : cases) {
    std::vector<std::string> args{"ground", "--rig", (dir / "rig.yaml").string(), "-o",
                                  out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args);
    EXPECT_NE(r.exit_code, 0) << extra[0];
    EXPECT_NE(r.err.find("error: "), std::string::npos);
    EXPECT_FALSE(fs::exists(out)) << extra[0];
  }
}

// A scene for `stereoguide sim render`: the humanoid-like head (f 600 px, baseline 0.09 m, mild
// distortion) `height_m` above a textured floor, pitched down by `pitch_deg`; optionally a 9x6
// board with 50 mm squares lying face up on the floor 1 mm above it (the board's thickness).
void write_floor_scene(const fs::path& p, double height_m, double pitch_deg, bool board,
                       double board_x_m = 1.0) {
  std::ofstream f(p);
  f << "%YAML:1.0\n---\n"
       "rig:\n  image_width: 640\n  image_height: 480\n"
       "  M1: [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]\n  D1: [-0.05, 0.01, 0.0, 0.0, 0.0]\n"
       "  M2: [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]\n  D2: [-0.05, 0.01, 0.0, 0.0, 0.0]\n"
       "  R: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n  T: [-0.09, 0, 0]\n"
    << "camera: { position_m: [0.0, 0.045, " << height_m << "], pitch_down_deg: " << pitch_deg
    << " }\n"
    << "render: { supersample: 2, noise_sigma: 1.0, blur_sigma_px: 0.5, seed: 0 }\n";
  if (board) {
    // Board frame = OpenCV object points, z into the board: face up means board z = −world z.
    f << "chessboards:\n  - { position_m: [" << board_x_m
      << ", 0.2, 0.001], rpy_deg: [180.0, 0.0, 0.0], cols: 9, rows: 6, "
         "square_m: 0.05 }\n";
  }
}

// Renders the scene into `dir` with the CLI (left.png, right.png, rig.yaml with the exact plane).
void render_scene(const ScratchDir& dir, double height_m, double pitch_deg, bool board,
                  double board_x_m = 1.0) {
  write_floor_scene(dir / "scene.yaml", height_m, pitch_deg, board, board_x_m);
  const auto r = run_cli(
      {"sim", "render", "--scene", (dir / "scene.yaml").string(), "--out", (dir / "sim").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

cv::Mat ground_plane_of(const fs::path& rig) {
  cv::FileStorage f(rig.string(), cv::FileStorage::READ);
  cv::Mat g;
  f["ground_plane"] >> g;
  return g;
}

TEST(GroundCli, BoardOnTheRenderedFloorGivesTheTruePlane) {
  ScratchDir dir;
  render_scene(dir, 1.2, 40.0, true);
  const cv::Mat truth = ground_plane_of(dir / "sim" / "rig.yaml");  // the exact plane of the pose
  ASSERT_EQ(truth.total(), 4u);
  const auto out = dir / "out.yaml";
  const auto r =
      run_cli({"ground", "--rig", (dir / "sim" / "rig.yaml").string(), "--left",
               (dir / "sim" / "left.png").string(), "--right", (dir / "sim" / "right.png").string(),
               "--board", "9x6", "--square", "0.05", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const cv::Mat g = ground_plane_of(out);
  ASSERT_EQ(g.total(), 4u);
  const double cos_angle = g.at<double>(0) * truth.at<double>(0) +
                           g.at<double>(1) * truth.at<double>(1) +
                           g.at<double>(2) * truth.at<double>(2);
  const double angle_deg = std::acos(std::min(1.0, cos_angle)) * 180 / M_PI;
  // The board's face is 1 mm above the floor: the plane through its corners is 1 mm nearer.
  const double height_error_m = g.at<double>(3) - (truth.at<double>(3) - 0.001);
  std::printf(
      "[calib-result] ground from rendered board: normal %.4f deg off, height %.5f m (truth %.5f, "
      "error %+.5f m); "
      "left/right disagreement %.4f deg, %.5f m\n",
      angle_deg, g.at<double>(3), truth.at<double>(3), height_error_m,
      j["normal_angle_deg"].get<double>(), j["offset_difference_m"].get<double>());
  std::fflush(stdout);  // before the next run_cli forks
  EXPECT_LT(angle_deg, 0.3);
  EXPECT_LT(std::abs(height_error_m), 0.005);
  EXPECT_LT(j["normal_angle_deg"].get<double>(), 0.5);
}

// Black-box findings of session 4, on one rendered board-on-the-floor pair:
//  - a wrong --square (0.025 for 0.05) wrote d = 0.60 m for 1.20 m with exit 0 (both cameras'
//    PnP agree, their baseline being parallel to the floor); the stereo-triangulated square now
//    refuses it;
//  - OpenCV stereo_calib's intrinsics.yml / extrinsics.yml (no image size) were refused with
//    "image size differs from the rig's image size"; the size now comes from the images;
//  - a bad -o / --json failed only after the fit (and a bad --json after the rig was written).
TEST(GroundCli, WrongSquareStereoCalibFilesAndOutputPaths) {
  ScratchDir dir;
  render_scene(dir, 1.2, 40.0, true);
  const auto sim = dir / "sim";
  const auto out = dir / "out.yaml";
  auto ground = [&](const fs::path& rig, std::vector<std::string> extra) {
    std::vector<std::string> args{"ground",
                                  "--rig",
                                  rig.string(),
                                  "--left",
                                  (sim / "left.png").string(),
                                  "--right",
                                  (sim / "right.png").string(),
                                  "--board",
                                  "9x6"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_cli(args);
  };
  auto r = ground(sim / "rig.yaml", {"--square", "0.025", "-o", out.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("error: the board's squares measure 0.05"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));

  r = ground(sim / "rig.yaml", {"--square", "0.05", "-o", (dir / "missing" / "out.yaml").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("output directory does not exist"), std::string::npos) << r.err;
  r = ground(sim / "rig.yaml", {"--square", "0.05", "-o", out.string(), "--json",
                                (dir / "missing" / "g.json").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("(--json)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "rig written although the command failed";

  // The rendered rig as OpenCV's stereo_calib writes it: intrinsics.yml + extrinsics.yml.
  {
    cv::FileStorage in((sim / "rig.yaml").string(), cv::FileStorage::READ);
    cv::FileStorage intr((dir / "intrinsics.yml").string(), cv::FileStorage::WRITE);
    cv::FileStorage extr((dir / "extrinsics.yml").string(), cv::FileStorage::WRITE);
    cv::Mat m;
    for (const char* k : {"M1", "D1", "M2", "D2"}) {
      in[k] >> m;
      intr << k << m;
    }
    for (const char* k : {"R", "T"}) {
      in[k] >> m;
      extr << k << m;
    }
  }
  r = ground(dir / "intrinsics.yml", {"--square", "0.05", "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["stereo_square_m"].get<double>(), 0.05, 0.001);
  EXPECT_NEAR(j["camera_height_m"].get<double>(), 1.199, 0.005);
  cv::FileStorage written(out.string(), cv::FileStorage::READ);
  EXPECT_EQ(static_cast<int>(written["image_width"]), 640);
}

// Review finding: the stereo square check took the median adjacent-corner distance, which depth
// noise at a grazing view biases up — the exact rig with the board 1.5 m ahead measured +2.0 % and
// was refused as "wrong --square". A similarity fit of the grid is unbiased there.
TEST(GroundCli, TheTrueRigPassesTheSquareCheckWithAFartherBoard) {
  ScratchDir dir;
  render_scene(dir, 1.2, 40.0, true, 1.5);
  const auto r =
      run_cli({"ground", "--rig", (dir / "sim" / "rig.yaml").string(), "--left",
               (dir / "sim" / "left.png").string(), "--right", (dir / "sim" / "right.png").string(),
               "--board", "9x6", "--square", "0.05", "-o", (dir / "out.yaml").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["stereo_square_m"].get<double>(), 0.05, 0.0005);
}

// The stereo-only floor fit (RANSAC on SAD-matched floor points) against the plane the user gives:
// it agrees when the head's kinematics are right and notices a camera bumped by 3 degrees.
TEST(GroundCli, StereoFloorCheckNoticesABumpedCamera) {
  for (const double true_pitch_deg : {28.0, 31.0}) {
    ScratchDir dir;
    render_scene(dir, 1.6, true_pitch_deg, false);
    const auto out = dir / "out.yaml";
    // The kinematics say 28 degrees: right for the first render, 3 degrees off for the second.
    const auto r = run_cli({"ground", "--rig", (dir / "sim" / "rig.yaml").string(), "--left",
                            (dir / "sim" / "left.png").string(), "--right",
                            (dir / "sim" / "right.png").string(), "--height", "1.6", "--pitch-deg",
                            "28", "-o", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j["stereo_floor_fit"].contains("normal_angle_deg")) << j.dump();
    const double angle_deg = j["stereo_floor_fit"]["normal_angle_deg"].get<double>();
    std::printf(
        "[calib-result] stereo floor check, camera pitched %.0f deg, kinematics say 28: %.3f deg, "
        "%.4f m, agrees %d\n",
        true_pitch_deg, angle_deg, j["stereo_floor_fit"]["height_difference_m"].get<double>(),
        j["stereo_floor_fit"]["agrees"].get<bool>());
    std::fflush(stdout);
    if (true_pitch_deg == 28.0) {
      EXPECT_LT(angle_deg, 1.0);
      EXPECT_TRUE(j["stereo_floor_fit"]["agrees"].get<bool>());
      EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
    } else {
      EXPECT_NEAR(angle_deg, 3.0, 1.0);
      EXPECT_FALSE(j["stereo_floor_fit"]["agrees"].get<bool>());
      EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
    }
    EXPECT_TRUE(fs::exists(out));  // the user's plane is still written; the check only warns
  }
}

}  // namespace
}  // namespace stereoguide::testing
