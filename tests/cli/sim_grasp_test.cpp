// `stereoguide sim grasp` contract: JSON with per-trial results and a summary, the results-doc
// section with its pictures, usage errors for bad options (and no output file).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

TEST(CliSimGrasp, WritesJsonAndItsResultsSection) {
  ScratchDir dir;
  const fs::path json = dir / "grasp.json", md = dir / "results.md";
  const auto r = run_cli({"sim", "grasp", "--trials", "2", "--seed", "3", "--speed-mps", "0.2,0.6",
                          "--prediction", "both", "--perception", "synthetic", "--json",
                          json.string(), "--results-doc", md.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream f(json);
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_EQ(j["trials"].size(), 8u);  // 2 trials × 2 speeds × 2 modes
  ASSERT_EQ(j["summary"].size(), 4u);
  for (const char* k : {"trial", "speed_mps", "prediction", "success", "time_to_grasp_s",
                        "distance_at_close_m", "head_rms_error_px", "mean_latency_ms"})
    EXPECT_TRUE(j["trials"][0].contains(k)) << k;
  for (const char* k : {"speed_mps", "prediction", "success_rate", "median_time_to_grasp_s",
                        "median_distance_at_close_m", "head_rms_error_px", "mean_latency_ms"})
    EXPECT_TRUE(j["summary"][0].contains(k)) << k;
  EXPECT_EQ(j["config"]["perception"], "synthetic");
  std::ifstream m(md);
  std::stringstream ss;
  ss << m.rdbuf();
  EXPECT_NE(ss.str().find("<!-- BEGIN sim grasp (synthetic) -->"), std::string::npos);
  EXPECT_NE(ss.str().find("stereoguide sim grasp --trials 2 --seed 3 --speed-mps 0.2,0.6"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "results" / "sim_grasp_success_synthetic.png"));
  EXPECT_TRUE(fs::exists(dir / "results" / "sim_grasp_track_synthetic.png"));
}

TEST(CliSimGrasp, BadOptionsAreErrorsAndWriteNothing) {
  ScratchDir dir;
  const fs::path json = dir / "grasp.json";
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--prediction", "maybe"},
                                                {"--perception", "psychic"},
                                                {"--trials", "0"},
                                                {"--speed-mps", "-1"}}) {
    std::vector<std::string> args{"sim", "grasp", "--json", json.string(), "--no-results"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args);
    EXPECT_NE(r.exit_code, 0) << extra[0];
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(json)) << extra[0];
  }
}

// Black-box findings: `--json` into a missing directory failed only after the whole Monte-Carlo
// run (minutes with the defaults); negative --threads and an infinite --max-time-s (a trial that
// never grasps would never end) were accepted, and a speed listed twice gave two identical rows.
TEST(CliSimGrasp, UnwritableJsonAndUnboundedOptionsFailBeforeTheRun) {
  ScratchDir dir;
  const std::vector<std::string> base{"sim",          "grasp", "--trials",     "1",
                                      "--speed-mps",  "0.2",   "--perception", "synthetic",
                                      "--prediction", "on",    "--no-results"};
  auto with = [&](const std::vector<std::string>& extra) { return run_cli_with(base, extra); };
  const auto r = with({"--json", (dir / "missing" / "g.json").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find("runs in"), std::string::npos) << "the experiment ran first: " << r.err;
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--threads", "-2"},
                                                {"--max-time-s", "inf"},
                                                {"--max-time-s", "1e9"},
                                                {"--speed-mps", "0.2,0.3,0.2"}}) {
    const auto e = with(extra);
    // A value no number option takes (a negative count, infinity) is a usage error: exit 2.
    EXPECT_EQ(e.exit_code, extra[0] == "--threads" || extra[1] == "inf" ? 2 : 1)
        << extra[0] << " " << extra[1] << ": " << e.err;
    EXPECT_EQ(e.err.rfind("error: ", 0), 0u) << e.err;
    EXPECT_TRUE(e.out.empty()) << extra[0];
  }
}

}  // namespace
}  // namespace stereoguide::testing
