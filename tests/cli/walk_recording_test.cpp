// The stream path against truth: `sim render --walk` writes a walk toward the stair as an EuRoC
// recording with truth.jsonl; `stairs --recording` replays it, and the distance of every frame
// with the stair fully in view must be within 1 % of the truth on at least 95 % of them.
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

std::vector<nlohmann::json> json_lines(std::istream& in) {
  std::vector<nlohmann::json> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(WalkRecordingCli, StairsOnARenderedWalkMatchesTruth) {
  ScratchDir dir;
  const fs::path rec = dir / "walk";
  // 10 frames at 640x480 over 0.6 m (2.0 m to 1.4 m from the stair): small, for the test budget.
  auto r =
      run_cli({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string(), "--walk",
               "--frames", "10", "--walk-m", "0.6", "--seed", "5", "--out", rec.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream truth_file(rec / "truth.jsonl");
  const auto truth = json_lines(truth_file);
  ASSERT_EQ(truth.size(), 10u);
  r = run_cli({"stairs", "--rig", (rec / "rig.yaml").string(), "--recording", rec.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream out(r.out);
  const auto records = json_lines(out);
  ASSERT_EQ(records.size(), truth.size());
  int in_view = 0, within = 0;
  for (std::size_t k = 0; k < records.size(); ++k) {
    EXPECT_EQ(records[k]["frame"], static_cast<int>(k));
    EXPECT_NEAR(records[k]["t_s"].get<double>(), truth[k]["t_s"].get<double>(), 1e-9);
    if (!truth[k]["stair"]["fully_in_view"].get<bool>()) continue;
    ++in_view;
    const double expected = truth[k]["stair"]["distance_m"].get<double>();
    if (records[k].value("found", false) && records[k]["distance_m"].is_number() &&
        std::abs(records[k]["distance_m"].get<double>() / expected - 1) <= 0.01)
      ++within;
  }
  EXPECT_GE(in_view, 8);  // the walk keeps the stair in view nearly all the way
  EXPECT_GE(within, 0.95 * in_view) << within << " of " << in_view << "\n" << r.out;
  EXPECT_NE(r.err.find("10 pairs read"), std::string::npos) << r.err;
}

TEST(WalkRecordingCli, DroppedRightFrameIsSkippedNotShifted) {
  ScratchDir dir;
  const fs::path rec = dir / "walk";
  auto r = run_cli({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string(),
                    "--walk", "--frames", "3", "--walk-m", "0.6", "--out", rec.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The right camera lost its middle frame: frames 0 and 2 pair, frame 1 is reported.
  std::ifstream in(rec / "cam1/data.csv");
  std::string header, first, second, third;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  std::getline(in, third);
  in.close();
  std::ofstream(rec / "cam1/data.csv", std::ios::trunc) << header << "\n"
                                                        << first << "\n"
                                                        << third << "\n";
  r = run_cli({"stairs", "--rig", (rec / "rig.yaml").string(), "--recording", rec.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream out(r.out);
  const auto records = json_lines(out);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_NEAR(records[1]["t_s"].get<double>(), 2 / 30.0, 1e-6);  // frame 2's time, not frame 1's
  EXPECT_NEAR(records[1]["distance_m"].get<double>(), 1.4, 0.014);
  EXPECT_NE(r.err.find("1 left and 0 right"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace stereoguide::testing

namespace stereoguide::testing {
namespace {

// --track on a standing head (a walk of 0 m: the same view, fresh noise on each frame): one
// filtered estimate, fused from every frame, at the true distance.
TEST(WalkRecordingCli, TrackFusesAStandingHeadsFrames) {
  ScratchDir dir;
  const fs::path rec = dir / "stand";
  auto r = run_cli({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string(),
                    "--walk", "--frames", "5", "--walk-m", "0", "--out", rec.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli(
      {"stairs", "--rig", (rec / "rig.yaml").string(), "--recording", rec.string(), "--track"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream out(r.out);
  const auto records = json_lines(out);
  ASSERT_EQ(records.size(), 5u);
  const auto& last = records.back()["track"];
  ASSERT_TRUE(last.is_object()) << records.back();
  EXPECT_EQ(last["accepted"], 5);
  EXPECT_NEAR(last["distance_m"].get<double>(), 2.0, 0.01 * 2.0);
  EXPECT_NEAR(last["yaw_deg"].get<double>(), 0.0, 1.0);
  EXPECT_TRUE(last["sigma_distance_m"].is_number());
  // One pair has nothing to track.
  r = run_cli({"stairs", "--rig", (rec / "rig.yaml").string(), "--left",
               (rec / "cam0/data/0.png").string(), "--right", (rec / "cam1/data/0.png").string(),
               "--track"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
}

}  // namespace
}  // namespace stereoguide::testing
