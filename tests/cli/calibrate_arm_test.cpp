// `stereoguide calibrate-arm` contract: a good moves file, NaN / too few / degenerate → exit 1.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

// p_ref = R d + c with R a 90° turn about z and c = (0.5, 0.2, 1.0); four non-coplanar moves.
std::string good_moves() {
  return R"({"moves": [
    {"delta_m": [0, 0, 0], "p_ref_m": [0.5, 0.2, 1.0]},
    {"delta_m": [0.1, 0, 0], "p_ref_m": [0.5, 0.3, 1.0]},
    {"delta_m": [0, 0.1, 0], "p_ref_m": [0.4, 0.2, 1.0]},
    {"delta_m": [0, 0, 0.1], "p_ref_m": [0.5, 0.2, 1.1]},
    {"delta_m": [0.1, 0.1, 0.1], "p_ref_m": [0.4, 0.3, 1.1]}]})";
}

TEST(CalibrateArmCli, SolvesRotationAndOffset) {
  ScratchDir dir;
  std::ofstream(dir / "moves.json") << good_moves();
  const auto r = run_cli({"calibrate-arm", "--moves", (dir / "moves.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["R_ref_arm"][0][1].get<double>(), -1.0, 1e-9);
  EXPECT_NEAR(j["R_ref_arm"][1][0].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["offset_ref_m"][2].get<double>(), 1.0, 1e-9);
  EXPECT_FALSE(j["separable"].get<bool>());
  EXPECT_LT(j["rms_m"].get<double>(), 1e-9);
}

TEST(CalibrateArmCli, BadMovesAreClearErrors) {
  ScratchDir dir;
  const std::pair<const char*, const char*> cases[] = {
      {R"({"moves": [{"delta_m": [0, 0, 0], "p_ref_m": [0.5, null, 1.0]}]})", "NaN"},
      {R"({"moves": [{"delta_m": [0, 0, 0], "p_ref_m": [0.5, 0.2, 1.0]}, {"delta_m": [0.1, 0, 0], "p_ref_m": [0.5, 0.3, 1.0]}]})",
       "at least 4"},
      {R"({"moves": [{"delta_m": [0, 0, 0], "p_ref_m": [0, 0, 1]}, {"delta_m": [0.1, 0, 0], "p_ref_m": [0.1, 0, 1]},
                     {"delta_m": [0, 0.1, 0], "p_ref_m": [0, 0.1, 1]}, {"delta_m": [0.1, 0.1, 0], "p_ref_m": [0.1, 0.1, 1]}]})",
       "degenerate"},
      {"{not json", "JSON"},
      // Black-box findings of session 4 (both were exit 0 with a wrong R): a misspelt R_arm_tool
      // (ignored, so the rotating moves were fitted as translations: residual 6.5 cm), and p_ref_m
      // in millimetres against delta_m in metres ("rms_m" 220).
      {R"({"moves": [{"delta_m": [0, 0, 0], "p_ref_m": [0.5, 0.2, 1.0], "R_arm_tol": [[1,0,0],[0,1,0],[0,0,1]]}]})",
       "unknown key 'R_arm_tol'"},
      {R"({"moves": [
    {"delta_m": [0, 0, 0], "p_ref_m": [500, 200, 1000]},
    {"delta_m": [0.1, 0, 0], "p_ref_m": [500, 300, 1000]},
    {"delta_m": [0, 0.1, 0], "p_ref_m": [400, 200, 1000]},
    {"delta_m": [0, 0, 0.1], "p_ref_m": [500, 200, 1100]},
    {"delta_m": [0.1, 0.1, 0.1], "p_ref_m": [400, 300, 1100]}]})",
       "do not fit one rigid transform"}};
  for (const auto& [text, expected] : cases) {
    std::ofstream(dir / "m.json") << text;
    const auto out = dir / "result.json";
    const auto r =
        run_cli({"calibrate-arm", "--moves", (dir / "m.json").string(), "--json", out.string()});
    EXPECT_EQ(r.exit_code, 1) << text;
    EXPECT_FALSE(std::filesystem::exists(out)) << text;  // no output file on error
    EXPECT_NE(r.err.find("error: "), std::string::npos);
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  }
}

// Noisy but consistent measurements (residual 0.028 m for moves spread over 0.085 m, 33 %) fail
// the default 25 % rigid-fit check with a hint at the option, and pass when it is raised.
TEST(CalibrateArmCli, NoisyMeasurementsPassWithARaisedResidualLimit) {
  ScratchDir dir;
  std::ofstream(dir / "m.json") << R"({"moves": [
    {"delta_m": [0, 0, 0], "p_ref_m": [0.53, 0.2, 1.0]},
    {"delta_m": [0.1, 0, 0], "p_ref_m": [0.6, 0.23, 1.0]},
    {"delta_m": [0, 0.1, 0], "p_ref_m": [0.5, 0.3, 0.97]},
    {"delta_m": [0, 0, 0.1], "p_ref_m": [0.47, 0.2, 1.1]},
    {"delta_m": [0.1, 0.1, 0.1], "p_ref_m": [0.6, 0.27, 1.13]}]})";
  const auto strict = run_cli({"calibrate-arm", "--moves", (dir / "m.json").string()});
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_NE(strict.err.find("--max-relative-rms"), std::string::npos) << strict.err;
  const auto loose =
      run_cli({"calibrate-arm", "--moves", (dir / "m.json").string(), "--max-relative-rms", "0.6"});
  ASSERT_EQ(loose.exit_code, 0) << loose.err;
  EXPECT_NEAR(nlohmann::json::parse(loose.out)["rms_m"].get<double>(), 0.0276, 0.001);
}

TEST(CalibrateArmCli, HandEyeStudyPrintsAllMethods) {
  ScratchDir dir;
  const auto r = run_cli({"calibrate-arm", "--hand-eye-study", "--trials", "10", "--results",
                          (dir / "results.md").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream doc(dir / "results.md");
  const std::string md((std::istreambuf_iterator<char>(doc)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("<!-- BEGIN hand_eye_study -->"), std::string::npos) << md;
  for (const char* m : {"tsai", "park", "horaud", "andreff", "daniilidis"})
    EXPECT_NE(md.find(m), std::string::npos) << m << "\n" << md;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["hand_eye_study"].size(), 5u);
  for (const auto& m : j["hand_eye_study"])
    EXPECT_LT(m["rotation_mean_deg"].get<double>(), 0.5) << m["method"];
}

}  // namespace
}  // namespace stereoguide::testing
