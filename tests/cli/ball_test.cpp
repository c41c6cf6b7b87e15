// `stereoguide ball` contract: JSON Lines per frame with the documented keys, found:false and
// null positions without a ball, errors (exit 1, "error: …", no output file) on bad input.
// Frames come from `stereoguide sim render` (an ROI render around a red ball, fast).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

// Renders frame k into dir/L_k.png, dir/R_k.png; returns the truth JSON. The ball (r = 5 cm)
// floats 1.5 m ahead, moving 2 cm left per frame; `with_ball` = false renders the same view without
// it.
struct BallPlacement {
  double x_m = 1.5, z_m = 0.87, radius_m = 0.05;
  std::string roi = "[180, 120, 280, 240]";
};

nlohmann::json render_frame(const ScratchDir& dir, int k, bool with_ball,
                            const std::string& albedo_rgb = "", const BallPlacement& at = {}) {
  const fs::path scene = dir / ("scene_" + std::to_string(k) + ".yaml");
  std::ofstream s(scene);
  s << "%YAML:1.0\n---\n"
    << "rig_file: \"" << data_path("../../scenes/humanoid_head_rig.yaml").string() << "\"\n"
    << "camera: { position_m: [0.0, 0.045, 1.0], yaw_deg: 0.0, pitch_down_deg: 5.0 }\n"
    << "render: { supersample: 2, noise_sigma: 1.0, blur_sigma_px: 0.5, seed: " << k
    << ", roi: " << at.roi << " }\n"
    << "wall: { normal: [-1.0, 0.0, 0.0], offset_m: -8.0 }\n";
  if (with_ball) {
    s << "spheres:\n  - { center_m: [" << at.x_m << ", " << 0.02 * k << ", " << at.z_m
      << "], radius_m: " << at.radius_m;
    if (!albedo_rgb.empty()) s << ", material: { albedo_rgb: " << albedo_rgb << " }";
    s << " }\n";
  }
  s.close();
  const fs::path out = dir / ("render_" + std::to_string(k));
  const auto r = run_cli({"sim", "render", "--scene", scene.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  fs::copy_file(out / "left.png", dir / ("L_" + std::to_string(k) + ".png"));
  fs::copy_file(out / "right.png", dir / ("R_" + std::to_string(k) + ".png"));
  std::ifstream t(out / "truth.json");
  return nlohmann::json::parse(t);
}

std::vector<nlohmann::json> parse_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(CliBall, TracksARenderedBallAndReportsLostFramesAsNotFound) {
  ScratchDir dir;
  std::vector<nlohmann::json> truth;
  for (int k = 0; k < 3; ++k) truth.push_back(render_frame(dir, k, true));
  render_frame(dir, 3, false);
  const std::string rig = (dir / "render_0" / "rig.yaml").string();
  const auto r = run_cli({"ball", "--rig", rig, "--left", (dir / "L_*.png").string(), "--right",
                          (dir / "R_*.png").string(), "--overlay-dir", (dir / "overlay").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = parse_lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  for (int k = 0; k < 3; ++k) {
    const auto& j = lines[static_cast<std::size_t>(k)];
    EXPECT_EQ(j["frame"], k);
    ASSERT_TRUE(j["found"].get<bool>()) << j.dump();
    const auto p_true = truth[static_cast<std::size_t>(k)]["spheres"][0]["center"]["p_left_m"];
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(j["position_m"][i].get<double>(), p_true[i].get<double>(), 0.003) << j.dump();
    EXPECT_NEAR(j["radius_m"].get<double>(), 0.05, 0.002);
    EXPECT_EQ(j["center_left_px"].size(), 2u);
    EXPECT_EQ(j["filtered_position_m"].size(), 3u);
    // No velocity estimate on a track's first frame: null, not the filter's zero prior.
    EXPECT_EQ(j["velocity_mps"].size(), k == 0 ? 0u : 3u) << j.dump();
  }
  const auto& lost = lines[3];
  EXPECT_FALSE(lost["found"].get<bool>());
  EXPECT_TRUE(lost["position_m"].is_null());
  EXPECT_TRUE(lost["filtered_position_m"].is_null());
  EXPECT_TRUE(lost["center_left_px"].is_null());
  EXPECT_TRUE(fs::exists(dir / "overlay" / "ball_000000.png"));
  EXPECT_TRUE(fs::exists(dir / "overlay" / "ball_000003.png"));
  // --json FILE gets the same lines.
  const fs::path json = dir / "out.jsonl";
  const auto r2 = run_cli({"ball", "--rig", rig, "--left", (dir / "L_*.png").string(), "--right",
                           (dir / "R_*.png").string(), "--json", json.string()});
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  std::ifstream f(json);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(parse_lines(ss.str()).size(), 4u);
  // The back-projected hue histogram (learnt from the first fix) finds the same ball.
  const auto r3 =
      run_cli({"ball", "--rig", rig, "--left", (dir / "L_*.png").string(), "--right",
               (dir / "R_*.png").string(), "--color-model", "hue-histogram", "--hist-bins", "24"});
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
  const auto hist_lines = parse_lines(r3.out);
  ASSERT_EQ(hist_lines.size(), 4u);
  for (int k = 0; k < 3; ++k) {
    const auto& j = hist_lines[static_cast<std::size_t>(k)];
    ASSERT_TRUE(j["found"].get<bool>()) << j.dump();
    const auto p_true = truth[static_cast<std::size_t>(k)]["spheres"][0]["center"]["p_left_m"];
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(j["position_m"][i].get<double>(), p_true[i].get<double>(), 0.003);
  }
  EXPECT_FALSE(hist_lines[3]["found"].get<bool>());
  // An unknown colour model is an error.
  const auto r4 = run_cli({"ball", "--rig", rig, "--left", (dir / "L_*.png").string(), "--right",
                           (dir / "R_*.png").string(), "--color-model", "ultraviolet"});
  EXPECT_EQ(r4.exit_code, 1) << r4.err;
  EXPECT_EQ(r4.err.rfind("error: ", 0), 0u) << r4.err;
}

TEST(CliBall, BadInputIsAnErrorAndWritesNothing) {
  ScratchDir dir;
  render_frame(dir, 0, true);
  render_frame(dir, 1, true);
  const std::string rig = (dir / "render_0" / "rig.yaml").string();
  const fs::path json = dir / "out.jsonl";
  auto expect_error = [&](const std::vector<std::string>& args, const std::string& what) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 1) << what << ": " << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << what << ": " << r.err;
    EXPECT_FALSE(fs::exists(json)) << what;
  };
  // A glob matching nothing.
  expect_error({"ball", "--rig", rig, "--left", (dir / "nothing_*.png").string(), "--right",
                (dir / "R_*.png").string(), "--json", json.string()},
               "empty glob");
  // Different counts.
  expect_error({"ball", "--rig", rig, "--left", (dir / "L_*.png").string(), "--right",
                (dir / "R_0.png").string(), "--json", json.string()},
               "different counts");
  // Different sizes: a half-size right image in the second pair.
  const cv::Mat small = cv::imread((dir / "R_1.png").string());
  cv::Mat half;
  cv::resize(small, half, cv::Size(), 0.5, 0.5);
  cv::imwrite((dir / "R_1.png").string(), half);
  expect_error({"ball", "--rig", rig, "--left", (dir / "L_*.png").string(), "--right",
                (dir / "R_*.png").string(), "--json", json.string()},
               "different sizes");
  // Two video files that do not exist.
  expect_error({"ball", "--rig", rig, "--left", (dir / "l.avi").string(), "--right",
                (dir / "r.avi").string(), "--json", json.string()},
               "missing videos");
}

// Black-box finding: unpadded numbering (l_8, l_9, l_10) was tracked in lexicographic order
// (l_10, l_8, l_9): the positions of the wrong frames, a velocity of the wrong sign, gated frames.
// Also: a track's first frame reported velocity [0, 0, 0] for a moving ball.
TEST(CliBall, UnpaddedFrameNumbersAreTrackedInNumericOrder) {
  ScratchDir dir;
  std::vector<nlohmann::json> truth;
  for (int k = 0; k < 3; ++k) {
    truth.push_back(render_frame(dir, k, true));
    const std::string n = std::to_string(8 + k);
    fs::rename(dir / ("L_" + std::to_string(k) + ".png"), dir / ("l_" + n + ".png"));
    fs::rename(dir / ("R_" + std::to_string(k) + ".png"), dir / ("r_" + n + ".png"));
  }
  const auto r = run_cli({"ball", "--rig", (dir / "render_0" / "rig.yaml").string(), "--left",
                          (dir / "l_*.png").string(), "--right", (dir / "r_*.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = parse_lines(r.out);
  ASSERT_EQ(lines.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(lines[k]["found"].get<bool>()) << lines[k].dump();
    const auto p_true = truth[k]["spheres"][0]["center"]["p_left_m"];
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(lines[k]["position_m"][i].get<double>(), p_true[i].get<double>(), 0.003) << k;
  }
  EXPECT_TRUE(lines[0]["velocity_mps"].is_null()) << lines[0].dump();
  // The ball moves 2 cm per frame toward world +y (left camera −x) at 30 frames/s: −0.6 m/s.
  EXPECT_NEAR(lines[2]["velocity_mps"][0].get<double>(), -0.6, 0.15) << lines[2].dump();
}

// Black-box finding: a blue ball with --hue-min-deg 200 --hue-max-deg 260 was never found
// (rejected_shape on every frame): the silhouette contrast was red's whatever the hue range.
TEST(CliBall, ABallOfAnotherColourIsFoundWithItsHueRange) {
  ScratchDir dir;
  std::vector<nlohmann::json> truth;
  for (int k = 0; k < 2; ++k) truth.push_back(render_frame(dir, k, true, "[0.06, 0.1, 0.8]"));
  const auto r = run_cli({"ball", "--rig", (dir / "render_0" / "rig.yaml").string(), "--left",
                          (dir / "L_*.png").string(), "--right", (dir / "R_*.png").string(),
                          "--hue-min-deg", "200", "--hue-max-deg", "260"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = parse_lines(r.out);
  ASSERT_EQ(lines.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_TRUE(lines[k]["found"].get<bool>()) << lines[k].dump();
    const auto p_true = truth[k]["spheres"][0]["center"]["p_left_m"];
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(lines[k]["position_m"][i].get<double>(), p_true[i].get<double>(), 0.003);
    EXPECT_NEAR(lines[k]["radius_m"].get<double>(), 0.05, 0.002);
  }
}

// Black-box finding: a ball 0.3 m away (fitted at 0.2999 m) or nearer was never found — the
// tracker's 0.3 m search limit, not settable. The CLI searches from 0.2 m, --min-depth-m sets it.
TEST(CliBall, ANearBallIsFoundAndTheDepthRangeIsAnOption) {
  ScratchDir dir;
  BallPlacement near;
  near.x_m = 0.25;
  near.z_m = 1.0 - 0.25 * std::tan(5.0 * std::numbers::pi / 180.0);  // on the optical axis
  near.radius_m = 0.03;
  near.roi = "[0, 100, 640, 280]";
  const auto truth = render_frame(dir, 0, true, "", near);
  const std::string rig = (dir / "render_0" / "rig.yaml").string();
  const std::vector<std::string> base{"ball",
                                      "--rig",
                                      rig,
                                      "--left",
                                      (dir / "L_*.png").string(),
                                      "--right",
                                      (dir / "R_*.png").string()};
  const auto r = run_cli(base);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto line = parse_lines(r.out).at(0);
  ASSERT_TRUE(line["found"].get<bool>()) << line.dump();
  const auto p_true = truth["spheres"][0]["center"]["p_left_m"];
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(line["position_m"][i].get<double>(), p_true[i].get<double>(), 0.002);
  auto with = [&](const std::vector<std::string>& extra) { return run_cli_with(base, extra); };
  const auto far_only = with({"--min-depth-m", "0.3"});
  ASSERT_EQ(far_only.exit_code, 0) << far_only.err;
  EXPECT_FALSE(parse_lines(far_only.out).at(0)["found"].get<bool>());
  const auto bad = with({"--min-depth-m", "2", "--max-depth-m", "1"});
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  EXPECT_EQ(bad.err.rfind("error: ", 0), 0u) << bad.err;
}

// Black-box findings on the source arguments: the same file/camera twice ran and reported
// rejected_shape on every frame; '' said only "video file not found"; a directory or a missing
// camera printed a dozen OpenCV backend warnings before our error; a --json path in a missing
// directory failed only after the whole sequence; a run failing part-way left its overlays.
TEST(CliBall, BadSourcesAreSingleNamedErrorsAndAFailedRunLeavesNoOverlays) {
  ScratchDir dir;
  render_frame(dir, 0, true);
  render_frame(dir, 1, true);
  const std::string rig = (dir / "render_0" / "rig.yaml").string();
  auto expect_error = [&](const std::vector<std::string>& extra, const std::string& needle) {
    std::vector<std::string> args{"ball", "--rig", rig};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 1) << needle << ": " << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << needle << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
        << "one line, no OpenCV log: " << r.err;
    EXPECT_TRUE(r.out.empty()) << needle;
  };
  const std::string l = (dir / "L_*.png").string(), rr = (dir / "R_*.png").string();
  expect_error({"--left", l, "--right", l}, "same source");
  expect_error({"--left", "", "--right", rr}, "--left");
  expect_error({"--left", dir.path().string(), "--right", (dir / "r.avi").string()},
               "is a directory");
  expect_error({"--left", "57", "--right", "58"}, "camera 57");
  expect_error({"--left", rig, "--right", (dir / "render_1" / "rig.yaml").string()},
               "cannot open as a video");
  // The JSON target is checked before any frame is read (frame 1 is corrupt below).
  std::ofstream(dir / "L_1.png") << "not a png";
  expect_error({"--left", l, "--right", rr, "--json", (dir / "missing" / "o.jsonl").string()},
               "missing");
  expect_error({"--left", l, "--right", rr, "--overlay-dir", rig}, "not a directory");
  // Frame 1 cannot be decoded: exit 1 naming it, and frame 0's overlay is removed again.
  const fs::path overlays = dir / "overlay";
  const auto bad = run_cli({"ball", "--rig", rig, "--left", l, "--right", rr, "--overlay-dir",
                            overlays.string(), "--json", (dir / "o.jsonl").string()});
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  EXPECT_NE(bad.err.find("L_1.png"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(overlays / "ball_000000.png"));
  EXPECT_FALSE(fs::exists(overlays)) << "the directory the failed run created is removed again";
  EXPECT_FALSE(fs::exists(dir / "o.jsonl"));
  // An earlier run's overlay in an existing directory is neither overwritten nor removed.
  fs::create_directories(overlays);
  std::ofstream(overlays / "ball_000000.png") << "earlier run";
  EXPECT_EQ(run_cli({"ball", "--rig", rig, "--left", l, "--right", rr, "--overlay-dir",
                     overlays.string()})
                .exit_code,
            1);
  std::ifstream earlier(overlays / "ball_000000.png");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(earlier), {}), "earlier run");
  // Greyscale frames: a note that no ball can be found, not just found: false.
  const cv::Mat grey = cv::imread((dir / "R_0.png").string(), cv::IMREAD_GRAYSCALE);
  cv::imwrite((dir / "gl_0.png").string(), grey);
  cv::imwrite((dir / "gr_0.png").string(), grey);
  const auto g = run_cli({"ball", "--rig", rig, "--left", (dir / "gl_*.png").string(), "--right",
                          (dir / "gr_*.png").string()});
  EXPECT_EQ(g.exit_code, 0) << g.err;
  EXPECT_NE(g.err.find("greyscale"), std::string::npos) << g.err;
  // Unquoted globs, expanded by the shell: a usage error that says to quote them.
  const auto unquoted = run_cli({"ball", "--rig", rig, "--left", (dir / "L_0.png").string(),
                                 (dir / "L_1.png").string(), "--right", (dir / "R_0.png").string(),
                                 (dir / "R_1.png").string()});
  EXPECT_EQ(unquoted.exit_code, 2) << unquoted.err;
  EXPECT_NE(unquoted.err.find("quote globs"), std::string::npos) << unquoted.err;
  EXPECT_TRUE(unquoted.out.empty());
  // Left and right swapped: no_stereo_match on every frame, and a note saying what is likely wrong.
  const auto swapped = run_cli({"ball", "--rig", rig, "--left", (dir / "R_0.png").string(),
                                "--right", (dir / "L_0.png").string()});
  EXPECT_EQ(swapped.exit_code, 0) << swapped.err;
  EXPECT_EQ(parse_lines(swapped.out).at(0)["status"], "no_stereo_match") << swapped.out;
  EXPECT_NE(swapped.err.find("swapped"), std::string::npos) << swapped.err;
}

}  // namespace
}  // namespace stereoguide::testing
