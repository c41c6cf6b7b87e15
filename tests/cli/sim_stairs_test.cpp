// CLI contract of `stereoguide sim stairs` (issue 6): JSON keys, strategies, bad arguments.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

TEST(SimStairsCli, WritesTrialsAndSummaryForEveryStrategy) {
  ScratchDir dir;
  const auto json = dir / "out.json";
  const auto md = dir / "results.md";
  const auto r = run_cli({"sim", "stairs", "--trials", "3", "--seed", "2", "--perception",
                          "synthetic", "--json", json.string(), "--results", md.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = read_json(json);
  ASSERT_EQ(j["trials"].size(), 9u);
  for (const auto& t : j["trials"]) {
    for (const char* key : {"trial", "strategy", "clearance_error_m", "yaw_error_deg", "steps",
                            "measurements", "success"}) {
      EXPECT_TRUE(t.contains(key)) << key;
    }
  }
  for (const char* s : {"open_loop", "staged", "every_step"}) {
    ASSERT_TRUE(j["summary"].contains(s)) << s;
    for (const char* key : {"success_rate", "median_clearance_error_m", "p95_clearance_error_m",
                            "p95_yaw_error_deg"}) {
      EXPECT_TRUE(j["summary"][s].contains(key)) << s << "." << key;
    }
  }
  std::ifstream in(md);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("<!-- BEGIN sim stairs (synthetic) -->"), std::string::npos);
  EXPECT_NE(text.str().find("stereoguide sim stairs --trials 3 --seed 2"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "results" / "sim_stairs_trajectory_synthetic.png"));
}

TEST(SimStairsCli, OneStrategyToStdout) {
  const auto r = run_cli({"sim", "stairs", "--trials", "2", "--strategy", "staged", "--perception",
                          "synthetic", "--no-results"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["trials"].size(), 2u);
  EXPECT_EQ(j["summary"].size(), 1u);
  EXPECT_TRUE(j["summary"].contains("staged"));
}

TEST(SimStairsCli, UnknownStrategyIsAnErrorWithoutOutputFile) {
  ScratchDir dir;
  const auto json = dir / "out.json";
  const auto r = run_cli({"sim", "stairs", "--trials", "2", "--strategy", "sideways", "--json",
                          json.string(), "--no-results"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("error: "), std::string::npos);
  EXPECT_NE(r.err.find("--strategy"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(json));
}

// Negative threads were silently all cores; a JSON path in a missing directory failed only after
// the whole run (its "N runs in" line came first).
TEST(SimStairsCli, BadThreadsAndJsonPathAreRefusedBeforeTheRun) {
  ScratchDir dir;
  const auto threads = run_cli({"sim", "stairs", "--trials", "1", "--perception", "synthetic",
                                "--threads", "-2", "--no-results"});
  EXPECT_EQ(threads.exit_code, 2);  // a usage error, as in every Monte-Carlo command
  EXPECT_NE(threads.err.find("--threads"), std::string::npos) << threads.err;
  EXPECT_TRUE(threads.out.empty());
  const auto missing = run_cli({"sim", "stairs", "--trials", "1", "--perception", "synthetic",
                                "--json", (dir / "missing" / "x.json").string(), "--no-results"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("--json"), std::string::npos) << missing.err;
  EXPECT_EQ(missing.err.find("runs in"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace stereoguide::testing
