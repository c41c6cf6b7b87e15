// CLI contract of `stereoguide sim stairs` (issue 6): JSON keys, strategies, bad arguments.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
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

// The paper's drift correction against a running mean and today's variance weighting, on the
// same trials. Measured (synthetic, 30 staged trials, seeds 3, 5, 7, 11): paper 93–97 % success,
// variance 93–100 %, mean 43–67 % with a p95 clearance error over 0.16 m — a running mean keeps
// the far, drifted first looks at full weight.
TEST(SimStairsCli, DriftFiltersRunOnTheSameTrialsInOneTable) {
  const auto r = run_cli({"sim", "stairs", "--trials", "30", "--seed", "5", "--strategy", "staged",
                          "--perception", "synthetic", "--filter", "paper,mean,variance"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["config"]["filter"], "paper");  // the first listed: trials and summary are its
  EXPECT_EQ(j["config"]["fixed_fraction"], 0.5);
  ASSERT_EQ(j["filter_comparison"].size(), 3u);
  std::map<std::string, nlohmann::json> by_filter;
  for (const auto& row : j["filter_comparison"]) {
    EXPECT_EQ(row["strategy"], "staged");
    EXPECT_EQ(row["trials"], 30);
    by_filter[row["filter"].get<std::string>()] = row;
  }
  EXPECT_EQ(by_filter["paper"]["success_rate"], j["summary"]["staged"]["success_rate"]);
  EXPECT_GE(by_filter["paper"]["success_rate"].get<double>(), 0.85);
  EXPECT_GE(by_filter["variance"]["success_rate"].get<double>(), 0.85);
  EXPECT_LT(by_filter["mean"]["success_rate"].get<double>(),
            by_filter["variance"]["success_rate"].get<double>());
  EXPECT_GT(by_filter["mean"]["p95_clearance_error_m"].get<double>(),
            2 * by_filter["variance"]["p95_clearance_error_m"].get<double>());
  EXPECT_NE(r.err.find("| `mean` | staged |"), std::string::npos) << r.err;

  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--filter", "kalman"}, "unknown filter 'kalman'"},
           {{"--filter", "mean,mean"}, "the filter mean is listed twice"},
           {{"--fraction", "0"}, "must lie in (0, 1]"}}) {
    std::vector<std::string> command{"sim", "stairs", "--trials", "2", "--perception", "synthetic"};
    command.insert(command.end(), args.begin(), args.end());
    const auto bad = run_cli(command);
    EXPECT_EQ(bad.exit_code, 1) << bad.err;
    EXPECT_NE(bad.err.find(message), std::string::npos) << bad.err;
  }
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
