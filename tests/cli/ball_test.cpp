// `stereoguide ball` contract: JSON Lines per frame with the documented keys, found:false and
// null positions without a ball, errors (exit 1, "error: …", no output file) on bad input.
// Frames come from `stereoguide sim render` (an ROI render around a red ball, fast).
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

// Renders frame k into dir/L_k.png, dir/R_k.png; returns the truth JSON. The ball (r = 5 cm)
// floats 1.5 m ahead, moving 2 cm left per frame; `with_ball` = false renders the same view without it.
nlohmann::json render_frame(const ScratchDir& dir, int k, bool with_ball) {
  const fs::path scene = dir / ("scene_" + std::to_string(k) + ".yaml");
  std::ofstream s(scene);
  s << "%YAML:1.0\n---\n"
    << "rig_file: \"" << data_path("../../scenes/humanoid_head_rig.yaml").string() << "\"\n"
    << "camera: { position_m: [0.0, 0.045, 1.0], yaw_deg: 0.0, pitch_down_deg: 5.0 }\n"
    << "render: { supersample: 2, noise_sigma: 1.0, blur_sigma_px: 0.5, seed: " << k
    << ", roi: [180, 120, 280, 240] }\n"
    << "wall: { normal: [-1.0, 0.0, 0.0], offset_m: -8.0 }\n";
  if (with_ball) s << "spheres:\n  - { center_m: [1.5, " << 0.02 * k << ", 0.87], radius_m: 0.05 }\n";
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
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["position_m"][i].get<double>(), p_true[i].get<double>(), 0.003) << j.dump();
    EXPECT_NEAR(j["radius_m"].get<double>(), 0.05, 0.002);
    EXPECT_EQ(j["center_left_px"].size(), 2u);
    EXPECT_EQ(j["filtered_position_m"].size(), 3u);
    EXPECT_EQ(j["velocity_mps"].size(), 3u);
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
  const auto r3 = run_cli({"ball", "--rig", rig, "--left", (dir / "L_*.png").string(), "--right",
                           (dir / "R_*.png").string(), "--color-model", "hue-histogram", "--hist-bins", "24"});
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
  const auto hist_lines = parse_lines(r3.out);
  ASSERT_EQ(hist_lines.size(), 4u);
  for (int k = 0; k < 3; ++k) {
    const auto& j = hist_lines[static_cast<std::size_t>(k)];
    ASSERT_TRUE(j["found"].get<bool>()) << j.dump();
    const auto p_true = truth[static_cast<std::size_t>(k)]["spheres"][0]["center"]["p_left_m"];
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["position_m"][i].get<double>(), p_true[i].get<double>(), 0.003);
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
  expect_error({"ball", "--rig", rig, "--left", (dir / "l.avi").string(), "--right", (dir / "r.avi").string(),
                "--json", json.string()},
               "missing videos");
}

}  // namespace
}  // namespace stereoguide::testing
