// `stereoguide calibrate` contract: JSON summary keys, rig file, bad input → exit 1, no rig file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

std::string samples(const std::string& pattern) {
  return (data_path("opencv-samples") / pattern).string();
}

// Copies the first `n` sample pairs into `dir` (left0X.jpg / right0X.jpg).
void copy_pairs(const ScratchDir& dir, int n) {
  for (int i = 1; i <= n; ++i) {
    std::string id = std::to_string(i);  // (no chained operator+: GCC 12's false -Wrestrict)
    if (i < 10) id.insert(0, 1, '0');
    fs::copy_file(samples("left" + id + ".jpg"), dir / ("left" + id + ".jpg"));
    fs::copy_file(samples("right" + id + ".jpg"), dir / ("right" + id + ".jpg"));
  }
}

TEST(CalibrateCli, OpenCvMethodOnSampleSet) {
  ScratchDir dir;
  const auto rig = dir / "rig.yaml";
  // --subpix-window fixed: OpenCV stereo_calib's refinement, so the numbers are OpenCV's own.
  const auto r =
      run_cli({"calibrate", "--board", "9x6", "--square", "0.025", "--left", samples("left*.jpg"),
               "--right", samples("right*.jpg"), "-o", rig.string(), "--subpix-window", "fixed"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["pairs_used"], 13);
  EXPECT_TRUE(j["pairs_skipped"].empty());
  EXPECT_NEAR(j["rms_left_px"].get<double>(), 0.408, 0.005);
  EXPECT_NEAR(j["rms_right_px"].get<double>(), 0.458, 0.005);
  EXPECT_NEAR(j["rms_stereo_px"].get<double>(), 0.447, 0.005);
  EXPECT_EQ(j["per_view"].size(), 13u);
  EXPECT_TRUE(j["left"]["parameters"]["fx"]["sigma"].is_number());
  EXPECT_GT(j["baseline_m"].get<double>(), 0.05);
  // The extrinsics' 1σ: 0.078 mm and 0.008-0.014 deg measured on this set.
  const auto& sigma = j["extrinsics_sigma"];
  EXPECT_NEAR(sigma["baseline_m"].get<double>(), 7.8e-5, 1e-5);
  ASSERT_EQ(sigma["R_deg"].size(), 3u);
  for (const auto& s : sigma["R_deg"]) EXPECT_NEAR(s.get<double>(), 0.011, 0.005);
  ASSERT_EQ(sigma["T_m"].size(), 3u);
  EXPECT_TRUE(fs::exists(rig));
  // The rig file is readable by the rig command's reader (OpenCV FileStorage keys of DESIGN.md).
  cv::FileStorage fsr(rig.string(), cv::FileStorage::READ);
  ASSERT_TRUE(fsr.isOpened());
  cv::Mat M1;
  fsr["M1"] >> M1;
  EXPECT_NEAR(M1.at<double>(0, 0), j["left"]["parameters"]["fx"]["value"].get<double>(), 1e-9);
}

TEST(CalibrateCli, EkfMethodOnSampleSet) {
  ScratchDir dir;
  const auto rig = dir / "rig.yaml";
  const auto r =
      run_cli({"calibrate", "--board", "9x6", "--square", "0.025", "--left", samples("left*.jpg"),
               "--right", samples("right*.jpg"), "-o", rig.string(), "--method", "ekf",
               "--results-doc", (dir / "results.md").string(), "--subpix-window", "fixed"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // --results-doc: both methods side by side in the `calibration` section, with issue 3's checks.
  std::ifstream doc(dir / "results.md");
  const std::string md((std::istreambuf_iterator<char>(doc)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("<!-- BEGIN calibration -->"), std::string::npos) << md;
  EXPECT_NE(md.find("| rms stereo (px) |"), std::string::npos) << md;
  EXPECT_NE(md.find("≤ 1.02: **pass**"), std::string::npos) << md;
  EXPECT_EQ(md.find("**FAIL**"), std::string::npos) << md;
  EXPECT_NE(md.find("| left fx |"), std::string::npos) << md;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "ekf");
  EXPECT_LT(j["rms_stereo_px"].get<double>(), 1.02 * 0.447);
  EXPECT_TRUE(j["ekf_converged"].get<bool>());
  EXPECT_GT(j["ekf_passes"].get<int>(), 3);
  EXPECT_TRUE(j["left"]["parameters"]["p1"]["sigma"].is_null());  // not in the paper's state
  EXPECT_FALSE(j["left"]["parameters"]["p1"]["estimated"].get<bool>());
  EXPECT_TRUE(fs::exists(rig));
}

TEST(CalibrateCli, SkipsPairsWhereTheBoardIsMissing) {
  ScratchDir dir;
  copy_pairs(dir, 4);
  // Replace one right view with a blank image: that pair is skipped and listed.
  cv::imwrite((dir / "right02.jpg").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  const auto r = run_cli({"calibrate", "--board", "9x6", "--square", "0.025", "--left",
                          (dir / "left*.jpg").string(), "--right", (dir / "right*.jpg").string(),
                          "-o", (dir / "rig.yaml").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["pairs_used"], 3);
  ASSERT_EQ(j["pairs_skipped"].size(), 1u);
  EXPECT_NE(j["pairs_skipped"][0]["right"].get<std::string>().find("right02"), std::string::npos);
  EXPECT_NE(j["pairs_skipped"][0]["reason"].get<std::string>().find("right"), std::string::npos);
}

struct BadCase {
  const char* name;
  void (*prepare)(const ScratchDir&);
  const char* expected_in_error;
};

void prepare_unreadable(const ScratchDir& d) {
  copy_pairs(d, 3);
  std::ofstream(d / "left02.jpg") << "not an image";
}
void prepare_mismatched(const ScratchDir& d) {
  copy_pairs(d, 3);
  cv::Mat img = cv::imread((d / "right03.jpg").string());
  cv::resize(img, img, cv::Size(320, 240));
  cv::imwrite((d / "right03.jpg").string(), img);
}
void prepare_never_found(const ScratchDir& d) {
  for (const char* n :
       {"left01.jpg", "left02.jpg", "left03.jpg", "right01.jpg", "right02.jpg", "right03.jpg"})
    cv::imwrite((d / n).string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));
}
void prepare_counts(const ScratchDir& d) {
  copy_pairs(d, 3);
  fs::remove(d / "right03.jpg");
}
void prepare_too_few(const ScratchDir& d) { copy_pairs(d, 2); }

class CalibrateBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CalibrateBadInput, ClearErrorNonZeroExitNoRigFile) {
  ScratchDir dir;
  GetParam().prepare(dir);
  const auto rig = dir / "rig.yaml";
  const auto r = run_cli({"calibrate", "--board", "9x6", "--square", "0.025", "--left",
                          (dir / "left*.jpg").string(), "--right", (dir / "right*.jpg").string(),
                          "-o", rig.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.find("error: ") == std::string::npos, false) << r.err;
  EXPECT_NE(r.err.find(GetParam().expected_in_error), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(rig));
  // No rig file and no temporary of it (".rig.tmp…yaml") is left behind.
  for (const auto& e : fs::directory_iterator(dir.path())) {
    const std::string name = e.path().filename().string();
    EXPECT_FALSE(name.rfind("rig.", 0) == 0 || name.rfind(".rig", 0) == 0)
        << "leftover " << e.path();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CalibrateBadInput,
    ::testing::Values(BadCase{"unreadable", prepare_unreadable, "cannot read image"},
                      BadCase{"mismatched", prepare_mismatched, "differs"},
                      BadCase{"never_found", prepare_never_found, "only 0 of 3"},
                      BadCase{"counts", prepare_counts, "counts differ"},
                      BadCase{"too_few", prepare_too_few, "at least 3"}),
    [](const auto& info) { return std::string(info.param.name); });

// The default refinement window is adaptive (it was OpenCV's fixed 11 px: on rendered boards like
// the sample set's that left fx 1 % and the baseline 3 % off, at 320x240 the baseline 15 % off).
// On the sample set itself the stereo RMS drops from 0.447 to 0.318 px.
TEST(CalibrateCli, DefaultWindowIsAdaptive) {
  ScratchDir dir;
  const auto r =
      run_cli({"calibrate", "--board", "9x6", "--square", "0.025", "--left", samples("left*.jpg"),
               "--right", samples("right*.jpg"), "-o", (dir / "rig.yaml").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["rms_stereo_px"].get<double>(), 0.318, 0.005);
  EXPECT_NEAR(j["baseline_m"].get<double>(), 0.0834, 0.0005);
}

// Output paths are checked before any work, and a bad --json no longer leaves a rig file behind
// (it was written, then the JSON failed: exit 1 with a new rig.yaml).
TEST(CalibrateCli, BadOutputPathsFailBeforeDetectionAndWriteNothing) {
  ScratchDir dir;
  const auto rig = dir / "rig.yaml";
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"-o", (dir / "missing" / "rig.yaml").string()},
        std::vector<std::string>{"-o", rig.string(), "--json",
                                 (dir / "missing" / "s.json").string()},
        std::vector<std::string>{"-o", dir.path().string()},
        std::vector<std::string>{"-o", rig.string(), "--results-doc",
                                 (dir / "missing" / "r.md").string()}}) {
    std::vector<std::string> args = {"calibrate",          "--board", "9x6",
                                     "--square",           "0.025",   "--left",
                                     samples("left*.jpg"), "--right", samples("right*.jpg")};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("detecting"), std::string::npos)
        << "checked only after the work: " << r.err;
    EXPECT_FALSE(fs::exists(rig)) << extra.back();
  }
}

// Two right images swapped: the pairs cannot fit one rig (stereo RMS 40 px, "baseline" 0.34 m for
// 0.084 m). That was exit 0 with that rig; now an error naming the worst pairs, and no rig file.
TEST(CalibrateCli, MismatchedPairsAreAnError) {
  ScratchDir dir;
  copy_pairs(dir, 6);
  fs::rename(dir / "right03.jpg", dir / "tmp.jpg");
  fs::rename(dir / "right06.jpg", dir / "right03.jpg");
  fs::rename(dir / "tmp.jpg", dir / "right06.jpg");
  const auto r = run_cli({"calibrate", "--board", "9x6", "--square", "0.025", "--left",
                          (dir / "left*.jpg").string(), "--right", (dir / "right*.jpg").string(),
                          "-o", (dir / "rig.yaml").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("error: the left and right views do not fit one rig"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("right03.jpg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "rig.yaml"));
}

// --right given the left images: was "error: zero baseline ... (calibration result:T)" after the
// whole calibration; now named up front. Left and right swapped: a warning (T_x > 0).
TEST(CalibrateCli, SameOrSwappedImageSetsAreNamed) {
  ScratchDir dir;
  copy_pairs(dir, 4);
  auto r = run_cli({"calibrate", "--board", "9x6", "--square", "0.025", "--left",
                    (dir / "left*.jpg").string(), "--right", (dir / "left*.jpg").string(), "-o",
                    (dir / "rig.yaml").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("error: --left and --right name the same image"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("detecting"), std::string::npos) << r.err;
  r = run_cli({"calibrate", "--board", "9x6", "--square", "0.025", "--left",
               (dir / "right*.jpg").string(), "--right", (dir / "left*.jpg").string(), "-o",
               (dir / "rig.yaml").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: T_x = "), std::string::npos) << r.err;
}

TEST(CalibrateCli, HugeBoardCountIsAClearError) {
  ScratchDir dir;
  const auto r = run_cli({"calibrate", "--board", "99999999999x6", "--square", "0.025", "--left",
                          samples("left*.jpg"), "--right", samples("right*.jpg"), "-o",
                          (dir / "rig.yaml").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("below 1000"), std::string::npos) << r.err;  // was "error: stoi"
  EXPECT_NE(r.err.find("(--board)"), std::string::npos) << r.err;
}

TEST(CalibrateCli, BadBoardIsAnError) {
  ScratchDir dir;
  const auto r =
      run_cli({"calibrate", "--board", "9by6", "--square", "0.025", "--left", samples("left*.jpg"),
               "--right", samples("right*.jpg"), "-o", (dir / "rig.yaml").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--board"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "rig.yaml"));
}

}  // namespace
}  // namespace stereoguide::testing
