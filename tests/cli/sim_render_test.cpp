// `stereoguide sim render` and `stereoguide demo`: files written, exit codes, no partial output.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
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
  const auto r = run_cli({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string(),
                          "--out", (dir / "out").string(), "--seed", "3"});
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
  const auto r =
      run_cli({"sim", "render", "--scene", bad.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(count_entries(dir / "out"), 0);
}

const std::string kSmallRig =
    "rig:\n  image_width: 160\n  image_height: 120\n"
    "  M1: [150, 0, 79.5, 0, 150, 59.5, 0, 0, 1]\n  D1: [0, 0, 0, 0, 0]\n"
    "  M2: [150, 0, 79.5, 0, 150, 59.5, 0, 0, 1]\n  D2: [0, 0, 0, 0, 0]\n"
    "  R: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n  T: [-0.1, 0, 0]\n";

// A camera under the floor failed only when rig.yaml was written, naming its temporary file and
// leaving the new output directory behind; a 20000 x 20000 image exhausted memory (bad_alloc at
// best). Both are now refused while reading, naming the key, with nothing created.
TEST(SimRenderCli, SceneErrorsFoundLateAreRefusedWhileReading) {
  ScratchDir dir;
  const fs::path under = dir / "under.yaml";
  std::ofstream(under) << "%YAML:1.0\n---\n"
                       << kSmallRig << "camera: { position_m: [0, 0, -1], pitch_down_deg: 10 }\n";
  const auto r =
      run_cli({"sim", "render", "--scene", under.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("under.yaml:camera.position_m"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("staging"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  std::string big = kSmallRig;
  big.replace(big.find("160"), 3, "20000");
  big.replace(big.find("120"), 3, "20000");
  const fs::path huge = dir / "huge.yaml";
  std::ofstream(huge) << "%YAML:1.0\n---\n"
                      << big << "camera: { position_m: [0, 0, 1], pitch_down_deg: 10 }\n"
                      << "render: { supersample: 1 }\n";
  const auto h =
      run_cli({"sim", "render", "--scene", huge.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(h.exit_code, 1);
  EXPECT_NE(h.err.find("huge.yaml:rig.image_width"), std::string::npos) << h.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Rendered truth against the geometry, computed here by hand: a sphere and a plate corner seen by
// a camera at (0, 0, 1) looking at (2, 0, 0.5), f = 150 px, 0.1 m baseline.
TEST(SimRenderCli, TruthMatchesHandProjectedGeometry) {
  ScratchDir dir;
  const fs::path scene = dir / "s.yaml";
  std::ofstream(scene) << "%YAML:1.0\n---\n"
                       << kSmallRig << "camera: { position_m: [0, 0, 1], look_at_m: [2, 0, 0.5] }\n"
                       << "render: { supersample: 1 }\nfloor: { enabled: 0 }\n"
                       << "plates:\n  - { position_m: [1.8, 0.4, 0.3], rpy_deg: [90, 0, -90] }\n";
  const auto r =
      run_cli({"sim", "render", "--scene", scene.string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir / "out" / "truth.json");
  const auto truth = nlohmann::json::parse(in);
  // Camera axes: z = (2, 0, −0.5)/|·|, x = z × up normalised = (0, −1, 0), y = z × x = (−0.5, 0,
  // −2)/|·|.
  const double n = std::sqrt(4.25);
  const std::array<double, 3> d{1.8, 0.4, 0.3 - 1.0};  // corner − camera centre (world)
  const double px = -d[1], py = (-0.5 * d[0] - 2 * d[2]) / n, pz = (2 * d[0] - 0.5 * d[2]) / n;
  const auto& corner = truth["plates"][0]["corners"][0];
  EXPECT_NEAR(corner["p_left_m"][2].get<double>(), pz, 1e-12);
  EXPECT_NEAR(corner["left_px"][0].get<double>(), 150 * px / pz + 79.5, 1e-9);
  EXPECT_NEAR(corner["left_px"][1].get<double>(), 150 * py / pz + 59.5, 1e-9);
  EXPECT_NEAR(corner["right_px"][0].get<double>(), 150 * (px - 0.1) / pz + 79.5, 1e-9);
  EXPECT_TRUE(corner["left_visible"].get<bool>());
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

// An empty or uncreatable --out failed with std::filesystem's "cannot create directories: Invalid
// argument []"; now it is refused before any stage runs, naming the option or the path.
TEST(DemoCli, RefusesAnEmptyOrUncreatableOutputPath) {
  const auto empty = run_cli({"demo", "--quick", "--out", ""});
  EXPECT_EQ(empty.exit_code, 1) << empty.err;
  EXPECT_EQ(empty.err.rfind("error: ", 0), 0u) << empty.err;
  EXPECT_NE(empty.err.find("(--out)"), std::string::npos) << empty.err;
  const auto proc = run_cli({"demo", "--quick", "--out", "/proc/stereoguide_no_such_dir/report"});
  EXPECT_EQ(proc.exit_code, 1) << proc.err;
  EXPECT_NE(proc.err.find("cannot create the report directory"), std::string::npos) << proc.err;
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
