// `stairs` and `obstacles` on a stream (docs/cli.md "Sources"): JSON Lines, one record per pair
// with frame and t_s; a frame that cannot be used is an `error` record and the stream goes on;
// --every, --max-frames; --json staged, --json-lines streamed; the summary on stderr.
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

// The default stair scene rendered once, copied as frames l_0..l_{n-1}; frame `bad` corrupt.
void make_sequence(const ScratchDir& dir, int n, int bad) {
  const auto r = run_cli({"sim", "render", "--scene", (kScenes / "default_stairs.yaml").string(),
                          "--out", (dir / "scene").string(), "--seed", "11"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int k = 0; k < n; ++k) {
    fs::copy_file(dir / "scene/left.png", dir / ("l_" + std::to_string(k) + ".png"));
    fs::copy_file(dir / "scene/right.png", dir / ("r_" + std::to_string(k) + ".png"));
  }
  if (bad >= 0) std::ofstream(dir / ("l_" + std::to_string(bad) + ".png"), std::ios::trunc) << "x";
}

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(StreamSourcesCli, StairsOnAGlobGivesOneRecordPerPairAndGoesOnAfterABadFrame) {
  ScratchDir dir;
  make_sequence(dir, 3, 1);
  const auto r = run_cli({"stairs", "--rig", (dir / "scene/rig.yaml").string(), "--left",
                          (dir / "l_*.png").string(), "--right", (dir / "r_*.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto records = json_lines(r.out);
  ASSERT_EQ(records.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(records[k]["frame"], k);
    EXPECT_TRUE(records[k]["t_s"].is_null());  // an image sequence has no timestamps
  }
  EXPECT_TRUE(records[0]["found"].get<bool>());
  EXPECT_NEAR(records[0]["distance_m"].get<double>(), records[2]["distance_m"].get<double>(), 0);
  ASSERT_TRUE(records[1].contains("error"));
  EXPECT_NE(records[1]["error"].get<std::string>().find("l_1.png"), std::string::npos);
  EXPECT_FALSE(records[1].contains("found"));
  EXPECT_NE(r.err.find("3 pairs read"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 with a detection, 1 errors"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("latency p50"), std::string::npos) << r.err;
}

TEST(StreamSourcesCli, EveryMaxFramesAndTheTwoJsonFiles) {
  ScratchDir dir;
  make_sequence(dir, 5, -1);
  const std::vector<std::string> in{"obstacles",
                                    "--rig",
                                    (dir / "scene/rig.yaml").string(),
                                    "--left",
                                    (dir / "l_*.png").string(),
                                    "--right",
                                    (dir / "r_*.png").string()};
  auto r = run_cli_with(
      in, {"--every", "2", "--max-frames", "2", "--json", (dir / "out.jsonl").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  auto records = json_lines(read_all(dir / "out.jsonl"));
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0]["frame"], 0);
  EXPECT_EQ(records[1]["frame"], 2);
  EXPECT_TRUE(records[1].contains("regions"));
  r = run_cli_with(in, {"--json-lines", (dir / "live.jsonl").string(), "--max-frames", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json_lines(read_all(dir / "live.jsonl")).size(), 1u);
  // Both files, or an overlay of a stream: usage errors before any work.
  r = run_cli_with(
      in, {"--json", (dir / "a.jsonl").string(), "--json-lines", (dir / "b.jsonl").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a.jsonl") || fs::exists(dir / "b.jsonl"));
  r = run_cli_with(in, {"--overlay", (dir / "o.png").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--overlay"), std::string::npos) << r.err;
}

TEST(StreamSourcesCli, BadSourcesAreClearErrors) {
  ScratchDir dir;
  make_sequence(dir, 1, -1);
  const std::string rig = (dir / "scene/rig.yaml").string();
  auto r = run_cli({"stairs", "--rig", rig});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("no source"), std::string::npos) << r.err;
  r = run_cli({"stairs", "--rig", rig, "--stereo", (dir / "none.avi").string(), "--left",
               (dir / "l_0.png").string(), "--right", (dir / "r_0.png").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("one source"), std::string::npos) << r.err;
  r = run_cli(
      {"stairs", "--rig", rig, "--stereo", (dir / "l_0.png").string(), "--layout", "diagonal"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--layout"), std::string::npos) << r.err;
  r = run_cli({"stairs", "--rig", rig, "--recording", dir.path().string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("data.csv"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

}  // namespace
}  // namespace stereoguide::testing

namespace stereoguide::testing {
namespace {

// SIGTERM mid-stream: the run ends after the pair in hand, exit 0, every written line complete,
// and the summary says it was stopped.
TEST(StreamSourcesCli, SigtermEndsTheRunWithCompleteRecords) {
  ScratchDir dir;
  make_sequence(dir, 1, -1);
  for (int k = 1; k < 300; ++k) {  // a long stream of one pair, linked, not copied
    fs::create_symlink(dir / "l_0.png", dir / ("l_" + std::to_string(k) + ".png"));
    fs::create_symlink(dir / "r_0.png", dir / ("r_" + std::to_string(k) + ".png"));
  }
  const fs::path out = dir / "live.jsonl", err = dir / "err.txt", rc = dir / "rc.txt";
  // Run by std::system's sh; killed once the first record is there (the handler is in place). Built
  // with a stream: GCC 12's -Wrestrict misfires on a long chain of std::string +.
  std::ostringstream command;
  command << "'" << SG_CLI_PATH << "' stairs --rig '" << (dir / "scene/rig.yaml").string()
          << "' --left '" << (dir / "l_*.png").string() << "' --right '"
          << (dir / "r_*.png").string() << "' --json-lines '" << out.string() << "' 2>'"
          << err.string() << "' & pid=$!; i=0; while [ ! -s '" << out.string()
          << "' ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i+1)); done; "
          << "kill -TERM $pid; wait $pid; echo $? >'" << rc.string() << "'";
  ASSERT_EQ(std::system(command.str().c_str()), 0);
  EXPECT_EQ(read_all(rc), "0\n") << read_all(err);
  const auto records = json_lines(read_all(out));  // throws on a partial line
  EXPECT_GE(records.size(), 1u);
  EXPECT_LT(records.size(), 300u);
  for (std::size_t k = 0; k < records.size(); ++k) EXPECT_EQ(records[k]["frame"], k);
  EXPECT_NE(read_all(err).find("stopped on request"), std::string::npos) << read_all(err);
}

}  // namespace
}  // namespace stereoguide::testing
