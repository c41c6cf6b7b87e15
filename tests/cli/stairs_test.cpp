// `stereoguide stairs`: contract keys, values against the renderer's truth, overlay, bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;
const fs::path kScenes = fs::path(SG_TEST_DATA_DIR).parent_path().parent_path() / "scenes";

// Renders scenes/default_stairs.yaml into dir/scene (left.png, right.png, rig.yaml, truth.json).
bool render_default(const ScratchDir& dir) {
  const auto r = run_cli({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string(),
                          "--out", (dir / "scene").string(), "--seed", "11"});
  return r.exit_code == 0;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(StairsCli, MeasuresTheDefaultSceneAgainstTruth) {
  ScratchDir dir;
  ASSERT_TRUE(render_default(dir));
  const auto s = dir / "scene";
  const auto r =
      run_cli({"stairs", "--rig", (s / "rig.yaml").string(), "--left", (s / "left.png").string(),
               "--right", (s / "right.png").string(), "--json", (dir / "out.json").string(),
               "--overlay", (dir / "overlay.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "overlay.png"));
  const auto j = nlohmann::json::parse(read_all(dir / "out.json"));
  for (const char* key : {"found", "endpoints_m", "step_height_m", "distance_m", "yaw_deg",
                          "method_estimates", "uncertainty", "timing_ms", "partial"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_TRUE(j["found"].get<bool>());
  const auto truth = nlohmann::json::parse(read_all(s / "truth.json"))["stairs"][0]["measurement"];
  const double d_true = truth["distance_m"].get<double>();
  EXPECT_NEAR(j["distance_m"].get<double>(), d_true, 0.005 * d_true);
  EXPECT_NEAR(j["yaw_deg"].get<double>(), truth["yaw_deg"].get<double>(), 0.5);
  EXPECT_NEAR(j["step_height_m"].get<double>(), truth["step_height_m"].get<double>(), 0.005);
  ASSERT_EQ(j["endpoints_m"].size(), 2u);
  EXPECT_EQ(j["endpoints_m"][0].size(), 3u);
  // Ordered by left-image u: the first end point is further left (smaller x in the camera frame).
  EXPECT_LT(j["endpoints_m"][0][0].get<double>(), j["endpoints_m"][1][0].get<double>());
  EXPECT_TRUE(j["method_estimates"].contains("floor_constraint"));
  EXPECT_TRUE(j["method_estimates"].contains("triangulation"));
  // The per-stage timing breakdown (issue 4 "Speed"): every stage, and they add up to ≤ the total.
  double sum = 0;
  for (const char* stage : {"colour", "off_plane", "edges", "hough", "lines", "matching"}) {
    ASSERT_TRUE(j["timing_ms"].contains(stage)) << stage;
    EXPECT_GE(j["timing_ms"][stage].get<double>(), 0.0) << stage;
    sum += j["timing_ms"][stage].get<double>();
  }
  EXPECT_LE(sum, j["timing_ms"]["total"].get<double>() + 1e-6);
  EXPECT_FALSE(j["partial"].get<bool>());
}

TEST(StairsCli, RigWithoutGroundPlaneSaysHowToAddOne) {
  ScratchDir dir;
  ASSERT_TRUE(render_default(dir));
  const auto s = dir / "scene";
  // Drop the ground_plane entry of the rig file (FileStorage YAML: the key and its matrix block).
  std::istringstream in(read_all(s / "rig.yaml"));
  std::ofstream out(dir / "rig_no_ground.yaml");
  std::string line;
  bool skipping = false;
  while (std::getline(in, line)) {
    if (line.rfind("ground_plane", 0) == 0) {
      skipping = true;
      continue;
    }
    if (skipping && (line.rfind("   ", 0) == 0 || line.rfind("  ", 0) == 0)) continue;
    skipping = false;
    out << line << "\n";
  }
  out.close();
  const auto r = run_cli({"stairs", "--rig", (dir / "rig_no_ground.yaml").string(), "--left",
                          (s / "left.png").string(), "--right", (s / "right.png").string(),
                          "--json", (dir / "out.json").string()});
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find("stereoguide ground"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

TEST(StairsCli, BadImagesExitOneWithoutOutput) {
  ScratchDir dir;
  ASSERT_TRUE(render_default(dir));
  const auto s = dir / "scene";
  std::ofstream(dir / "junk.png") << "not an image";
  auto r =
      run_cli({"stairs", "--rig", (s / "rig.yaml").string(), "--left", (dir / "junk.png").string(),
               "--right", (s / "right.png").string(), "--json", (dir / "out.json").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("error:"), std::string::npos);
  // Images of different sizes.
  const auto cones = data_path("middlebury-cones/left.png").string();
  r = run_cli({"stairs", "--rig", (s / "rig.yaml").string(), "--left", (s / "left.png").string(),
               "--right", cones, "--json", (dir / "out.json").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("size"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

// Black-box findings (session 4). Outputs are checked before any work and written together: a
// --json into a missing directory used to leave the overlay written; an overlay extension OpenCV
// cannot encode failed only after the run. A greyscale image used to be converted and give "no
// region of the stair colour"; trailing text and out-of-range HSV bounds were accepted.
TEST(StairsCli, BadOutputsAndOptionsFailBeforeAnyOutput) {
  ScratchDir dir;
  ASSERT_TRUE(render_default(dir));
  const auto s = dir / "scene";
  const std::vector<std::string> in{"stairs",
                                    "--rig",
                                    (s / "rig.yaml").string(),
                                    "--left",
                                    (s / "left.png").string(),
                                    "--right",
                                    (s / "right.png").string()};
  auto with = [&](const std::vector<std::string>& extra) { return run_cli_with(in, extra); };
  auto r = with(
      {"--json", (dir / "missing" / "out.json").string(), "--overlay", (dir / "ov.png").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "ov.png"));
  r = with({"--json", (dir / "out.json").string(), "--overlay", (dir / "ov.txt").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--overlay"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  for (const char* hsv : {"35,70,30,99", "300,70,30", "35,70"}) {
    r = with({"--hsv-low", hsv, "--json", (dir / "out.json").string()});
    EXPECT_EQ(r.exit_code, 1) << hsv;
    EXPECT_NE(r.err.find("--hsv-low"), std::string::npos) << r.err;
  }
  // Swapped H bounds (90..35) read as a range through 0 would be nearly every hue: refused.
  r = with(
      {"--hsv-low", "90,70,30", "--hsv-high", "35,255,255", "--json", (dir / "out.json").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("swapped"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  // A greyscale left image (the sample chessboard views are 8-bit grey JPEGs of the rig's
  // 640×480, so the size check, which comes first, passes).
  r = run_cli({"stairs", "--rig", (s / "rig.yaml").string(), "--left",
               data_path("opencv-samples/left01.jpg").string(), "--right",
               (s / "right.png").string(), "--json", (dir / "out.json").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("greyscale"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  // Both outputs, and no temporary left behind.
  r = with({"--json", (dir / "out.json").string(), "--overlay", (dir / "ov.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "ov.png"));
  EXPECT_TRUE(nlohmann::json::parse(read_all(dir / "out.json"))["found"].get<bool>());
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace stereoguide::testing
