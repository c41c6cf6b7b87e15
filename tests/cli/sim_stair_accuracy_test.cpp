// `stereoguide sim stair-accuracy`: a one-detection run (≈ 3 s) checks the JSON contract, the
// measured errors against the issue 4 bounds and the results section written to a temporary
// markdown file (never docs/); bad options are refused without output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SimStairAccuracyCli, SmallRunWritesJsonAndTheResultsSection) {
  ScratchDir dir;
  const fs::path md = dir / "results.md";
  const auto r = run_cli({"sim", "stair-accuracy", "--detections", "1", "--distances", "2",
                          "--no-sgbm", "--threads", "1", "--seed", "3", "--json",
                          (dir / "out.json").string(), "--results-doc", md.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_all(dir / "out.json"));
  for (const char* key : {"distances_m", "detections_per_distance", "seed", "seconds", "rows",
                          "peak_detectors", "separation", "min_separation_px", "mean_wall_ms"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["detections_per_distance"].get<int>(), 1);
  EXPECT_EQ(j["seed"].get<int>(), 3);
  ASSERT_EQ(j["rows"].size(), 1u);
  const auto& row = j["rows"][0];
  EXPECT_DOUBLE_EQ(row["distance_m"].get<double>(), 2.0);
  for (const char* method : {"floor_constraint", "triangulation", "sgbm_plane_fit"}) {
    ASSERT_TRUE(row.contains(method)) << method;
    for (const char* key : {"found", "mean_abs_distance_pct", "max_abs_distance_pct",
                            "mean_abs_yaw_deg", "max_abs_yaw_deg", "mean_abs_step_height_mm"})
      EXPECT_TRUE(row[method].contains(key)) << method << "." << key;
  }
  // --no-sgbm: the dense baseline did not run.
  EXPECT_EQ(row["sgbm_plane_fit"]["found"].get<int>(), 0);
  // The one in-view detection is found and within the bounds (0.5 %, 0.5°, 5 mm).
  // (Seed 3 draws a head that sees the baseline; the run is deterministic.)
  ASSERT_EQ(row["trials"].get<int>(), 1);
  EXPECT_EQ(row["out_of_view"].get<int>(), 0);
  const auto& fc = row["floor_constraint"];
  EXPECT_EQ(fc["found"].get<int>(), 1);
  EXPECT_LT(fc["max_abs_distance_pct"].get<double>(), 0.5);
  EXPECT_LT(fc["max_abs_yaw_deg"].get<double>(), 0.5);
  EXPECT_LT(fc["mean_abs_step_height_mm"].get<double>(), 5.0);
  EXPECT_TRUE(j["peak_detectors"].contains("enhanced"));
  EXPECT_TRUE(j["peak_detectors"].contains("nms"));
  EXPECT_FALSE(j["separation"].empty());
  // The results section and its plot went to the temporary document's folder only.
  const std::string text = read_all(md);
  EXPECT_NE(text.find("<!-- BEGIN sim stair-accuracy -->"), std::string::npos)
      << text.substr(0, 200);
  EXPECT_NE(text.find("<!-- END sim stair-accuracy -->"), std::string::npos);
  EXPECT_NE(text.find("stereoguide sim stair-accuracy --detections 1"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dir / "results" / "stair_accuracy_vs_distance.png"));
}

TEST(SimStairAccuracyCli, RefusesBadOptionsWithoutOutput) {
  ScratchDir dir;
  const std::string json = (dir / "out.json").string();
  struct Case {
    std::vector<std::string> args;
    int exit_code;
  };
  const std::vector<Case> cases = {
      {{"--detections", "0"}, 1}, {{"--distances", "0.1"}, 1},   {{"--distances", "2", "25"}, 1},
      {{"--threads", "-1"}, 2},   {{"--detections", "many"}, 2}, {{"--no-such-option"}, 2},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args{"sim",       "stair-accuracy", "--no-results",
                                  "--no-sgbm", "--json",         json};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("error:"), std::string::npos) << c.args[0];
    EXPECT_FALSE(fs::exists(json)) << c.args[0];
  }
}

// The results document (written only when asked) is tested for every command in
// results_doc_test.cpp.

}  // namespace
}  // namespace stereoguide::testing
