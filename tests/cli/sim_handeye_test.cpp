// CLI contract of `stereoguide sim handeye` (DESIGN.md command line; issue 7 JSON keys).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

using stereoguide::testing::run_cli;
using stereoguide::testing::run_cli_with;
using stereoguide::testing::ScratchDir;

TEST(SimHandeyeCli, WritesTheSettingsJsonWithTheContractKeys) {
  ScratchDir dir;
  const auto json_path = dir / "he.json";
  const auto md = dir / "results.md";
  const auto r =
      run_cli({"sim",          "handeye",  "--trials",  "2",    "--seed",    "3",
               "--focal-mm",   "35,45",    "--mode",    "both", "--corners", "analytic",
               "--baseline-m", "0.94",     "--depth-m", "2.05", "--json",    json_path.string(),
               "--results-md", md.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(json_path);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j.at("settings").size(), 4u);
  for (const auto& s : j.at("settings")) {
    EXPECT_TRUE(s.at("focal_mm").is_number());
    EXPECT_TRUE(s.at("mode") == "static" || s.at("mode") == "fixating");
    EXPECT_EQ(s.at("trials"), 2);
    for (const char* axis : {"x", "y", "z"}) {
      for (const char* k : {"max_pos_mm", "max_neg_mm", "mean_mm", "std_mm", "expected_max_mm"})
        EXPECT_TRUE(s.at("axes").at(axis).at(k).is_number()) << axis << " " << k;
    }
  }
  std::ifstream doc(md);
  std::string text((std::istreambuf_iterator<char>(doc)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("sim handeye"), std::string::npos);
}

TEST(SimHandeyeCli, BadArgumentsFailWithoutOutput) {
  ScratchDir dir;
  const auto json_path = dir / "he.json";
  const auto r = run_cli({"sim", "handeye", "--trials", "1", "--mode", "sideways", "--json",
                          json_path.string(), "--no-results-md"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(json_path));
  const auto r2 = run_cli({"sim", "handeye", "--trials", "1", "--depth-m", "50", "--json",
                           json_path.string(), "--no-results-md"});
  EXPECT_NE(r2.exit_code, 0);
  EXPECT_NE(r2.err.find("error"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(json_path));
}

// The claim switches (paper B, one switch each): valid values run and are echoed in the JSON
// config; unknown ones fail before any trial, with no output.
TEST(SimHandeyeCli, ClaimSwitchesAreCheckedAndRecorded) {
  ScratchDir dir;
  const auto json_path = dir / "he.json";
  const auto r =
      run_cli({"sim", "handeye", "--trials", "1", "--focal-mm", "45", "--mode", "static",
               "--corners", "analytic", "--after-zoom", "reprobe", "--start-map-rig-error", "0.1",
               "--update", "none", "--json", json_path.string(), "--no-results-md"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(json_path);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("config").at("after_zoom"), "reprobe");
  EXPECT_EQ(j.at("config").at("start_map_rig_error"), 0.1);
  EXPECT_EQ(j.at("config").at("corners"), "analytic");
  std::filesystem::remove(json_path);
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--after-zoom", "zoom-only"},
                                              {"--corners", "checker"},
                                              {"--start-map-rig-error", "-0.1"}}) {
    std::vector<std::string> args{"sim",    "handeye",          "--trials",       "1",
                                  "--json", json_path.string(), "--no-results-md"};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto b = run_cli(args);
    EXPECT_NE(b.exit_code, 0) << bad[0];
    EXPECT_FALSE(std::filesystem::exists(json_path)) << bad[0];
  }
}

TEST(SimHandeyeCli, RobustnessWritesItsTableAndJson) {
  ScratchDir dir;
  const auto json_path = dir / "rob.json";
  const auto md = dir / "results.md";
  const auto r =
      run_cli({"sim", "handeye", "--robustness", "--trials", "2", "--seed", "3", "--focal-mm", "45",
               "--corners", "analytic", "--json", json_path.string(), "--results-md", md.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(json_path);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j.at("robustness").size(), 8u);
  for (const auto& row : j.at("robustness")) {
    for (const char* k : {"uncalibrated", "calibrated_absolute", "calibrated_relative"}) {
      EXPECT_TRUE(row.at(k).at("rms_mm").is_number()) << k;
      EXPECT_TRUE(row.at(k).at("max_mm").is_number()) << k;
    }
  }
  std::ifstream doc(md);
  std::string text((std::istreambuf_iterator<char>(doc)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("BEGIN sim-handeye-robustness"), std::string::npos);
  EXPECT_NE(text.find("vergence +0.5 deg"), std::string::npos);
}

// Refused before any trial runs: a baseline whose one-pixel bound is NaN (it reached the JSON as
// null), negative threads (silently all cores), a JSON path in a missing directory (failed only
// after the whole run).
TEST(SimHandeyeCli, BadGeometryThreadsAndJsonPathAreRefusedUpFront) {
  ScratchDir dir;
  const auto json_path = dir / "he.json";
  const auto base =
      std::vector<std::string>{"sim",    "handeye", "--trials",  "1",        "--focal-mm",  "35",
                               "--mode", "static",  "--corners", "analytic", "--no-results"};
  auto with = [&](const std::vector<std::string>& extra) { return run_cli_with(base, extra); };
  const auto tiny = with({"--baseline-m", "1e-12", "--json", json_path.string()});
  EXPECT_NE(tiny.exit_code, 0);
  EXPECT_NE(tiny.err.find("--baseline-m"), std::string::npos) << tiny.err;
  const auto threads = with({"--threads", "-1", "--json", json_path.string()});
  EXPECT_NE(threads.exit_code, 0);
  EXPECT_NE(threads.err.find("--threads"), std::string::npos) << threads.err;
  EXPECT_FALSE(std::filesystem::exists(json_path));
  const auto missing = with({"--json", (dir / "no" / "such" / "he.json").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err.rfind("error: ", 0), 0u) << missing.err;
  EXPECT_NE(missing.err.find("--json"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
  const auto robust = with({"--robustness", "--json", (dir / "no" / "rob.json").string()});
  EXPECT_NE(robust.err.find("--json"), std::string::npos) << robust.err;
}
