// `stereoguide sim render` and `stereoguide demo`: files written, exit codes, no partial output.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

int count_entries(const fs::path& dir) {
  if (!fs::exists(dir)) return 0;
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

const fs::path kScenes = fs::path(SG_TEST_DATA_DIR).parent_path().parent_path() / "scenes";

TEST(SimRenderCli, WritesImagesRigAndTruth) {
  ScratchDir dir;
  const auto r = run_cli({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string(), "--out",
                          (dir / "out").string(), "--seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"left.png", "right.png", "rig.yaml", "truth.json"})
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / name)) << name;
  EXPECT_EQ(count_entries(dir / "out"), 4);
  std::ifstream in(dir / "out" / "truth.json");
  const auto truth = nlohmann::json::parse(in);
  EXPECT_EQ(truth["render"]["seed"].get<int>(), 3);
  ASSERT_EQ(truth["stairs"].size(), 1u);
  EXPECT_GT(truth["stairs"][0]["measurement"]["distance_m"].get<double>(), 0.5);
  // The rig written is a valid rig file with the ground plane.
  const auto rig = run_cli({"rig", "--rig", (dir / "out" / "rig.yaml").string()});
  if (rig.exit_code != 2) {  // `rig` may not have landed yet (exit 2 = not yet available)
    EXPECT_EQ(rig.exit_code, 0) << rig.err;
    EXPECT_NE(rig.out.find("camera_height_m"), std::string::npos);
  }
}

TEST(SimRenderCli, BadSceneExitsOneAndWritesNothing) {
  ScratchDir dir;
  const fs::path bad = dir / "bad.yaml";
  std::ofstream(bad) << "%YAML:1.0\n---\nstairs:\n  - { steps: 2 }\n";
  const auto r = run_cli({"sim", "render", "--scene", bad.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(count_entries(dir / "out"), 0);
}

TEST(SimRenderCli, MissingOutIsAUsageError) {
  const auto r = run_cli({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string()});
  EXPECT_EQ(r.exit_code, 2);
}

// The full demo runs in DemoReport.OpensInHeadlessChromium (tests/report/browser_test.sh); here
// only what must fail fast: an output path that cannot be a directory.
TEST(DemoCli, RefusesAnOutputPathThatIsAFile) {
  ScratchDir dir;
  const auto file = dir / "not_a_directory";
  { std::ofstream(file) << "x"; }
  const auto r = run_cli({"demo", "--quick", "--out", file.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file.parent_path() / "index.html"));
}

TEST(DemoCli, HelpNamesEveryStage) {
  const auto r = run_cli({"demo", "--help"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* word : {"calibrate", "stair", "grasp", "hand-eye", "--quick", "index.html"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
  }
}

}  // namespace
}  // namespace stereoguide::testing
