// `stereoguide obstacles`: off-floor regions of the default scene (stair and ball) with footprints.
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

bool render_default_scene(const ScratchDir& dir) {
  return run_cli({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string(), "--out",
                  (dir / "scene").string(), "--seed", "2"})
             .exit_code == 0;
}

TEST(ObstaclesCli, FindsOffFloorRegionsWithFootprints) {
  ScratchDir dir;
  ASSERT_TRUE(render_default_scene(dir));
  const auto s = dir / "scene";
  const auto r =
      run_cli({"obstacles", "--rig", (s / "rig.yaml").string(), "--left", (s / "left.png").string(),
               "--right", (s / "right.png").string(), "--overlay", (dir / "ov.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GE(j["count"].get<int>(), 1);
  std::ifstream in(s / "truth.json");
  const auto truth = nlohmann::json::parse(in);
  const double stair_distance = truth["stairs"][0]["measurement"]["distance_m"].get<double>();
  // Every footprint lies on the floor in front of the camera, not closer than 0.5 m, and not beyond
  // the farthest structure in view: the wall at x = 8 m, whose foot reaches ≈ 12 m at the image's
  // upper corners.
  for (const auto& reg : j["regions"]) {
    ASSERT_GE(reg["footprint_m"].size(), 1u);
    EXPECT_GT(reg["nearest_distance_m"].get<double>(), 0.5);
    EXPECT_LT(reg["nearest_distance_m"].get<double>(), 13.0);
  }
  // Some region is at the stair (its nearest footprint within 0.5 m of the stair's distance).
  bool near_stair = false;
  for (const auto& reg : j["regions"])
    near_stair =
        near_stair || std::abs(reg["nearest_distance_m"].get<double>() - stair_distance) < 0.5;
  EXPECT_TRUE(near_stair);
  EXPECT_TRUE(fs::is_regular_file(dir / "ov.png"));
}

// Black-box findings (session 4): a --json into a missing directory used to leave the overlay
// written; --min-area took negative values; regions now say when the image border cuts them.
TEST(ObstaclesCli, BadOutputsFailBeforeAnyOutput) {
  ScratchDir dir;
  ASSERT_TRUE(render_default_scene(dir));
  const auto s = dir / "scene";
  const std::vector<std::string> in{"obstacles",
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
  r = with({"--min-area", "-5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--min-area"), std::string::npos) << r.err;
  r = with({});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const auto& reg : j["regions"]) EXPECT_TRUE(reg.contains("cut_by_image_border"));
}

}  // namespace
}  // namespace stereoguide::testing
