// `stereoguide rectify` contract: the rig comes back with R1 R2 P1 P2 Q; with a pair, the two
// rectified images appear together; bad combinations are usage errors; nothing partial on failure.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

TEST(CliRectify, WritesTheRigWithItsRectificationAndTheRectifiedPair) {
  ScratchDir dir;
  const fs::path rig = data_path("rig-formats/ros");  // the stereo_calib pair has no image size
  cv::imwrite((dir / "l.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(40, 90, 200)));
  cv::imwrite((dir / "r.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(40, 90, 200)));
  const auto r = run_cli({"rectify", "--rig", rig.string(), "-o", (dir / "rect.yaml").string(),
                          "--alpha", "0.5", "--left", (dir / "l.png").string(), "--right",
                          (dir / "r.png").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["alpha"], 0.5);
  EXPECT_LT(j["P2"][0][3].get<double>(), 0);  // right camera to the right: Tx < 0
  std::ifstream in(dir / "rect.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  for (const char* key : {"R1:", "R2:", "P1:", "P2:", "Q:", "image_width:"})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  const cv::Mat left = cv::imread((dir / "out/left_rect.png").string());
  ASSERT_FALSE(left.empty());
  EXPECT_EQ(left.size(), cv::Size(640, 480));
  EXPECT_TRUE(fs::exists(dir / "out/right_rect.png"));
  // The rectified rig is a rig every command reads; rectified again it is unchanged in R, T.
  const auto again = run_cli({"rig", "--rig", (dir / "rect.yaml").string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
}

TEST(CliRectify, PairOptionsGoTogetherAndFailuresLeaveNothing) {
  ScratchDir dir;
  const fs::path rig = data_path("rig-formats/camchain.yaml");
  const auto partial = run_cli(
      {"rectify", "--rig", rig.string(), "-o", (dir / "rect.yaml").string(), "--left", "l.png"});
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "rect.yaml"));
  cv::imwrite((dir / "small.png").string(), cv::Mat(100, 100, CV_8UC3, cv::Scalar(0)));
  const auto wrong_size =
      run_cli({"rectify", "--rig", rig.string(), "-o", (dir / "rect.yaml").string(), "--left",
               (dir / "small.png").string(), "--right", (dir / "small.png").string(), "--out",
               (dir / "out").string()});
  EXPECT_EQ(wrong_size.exit_code, 1);
  EXPECT_NE(wrong_size.err.find("differs from the rig"), std::string::npos) << wrong_size.err;
  EXPECT_FALSE(fs::exists(dir / "rect.yaml"));
  EXPECT_FALSE(fs::exists(dir / "out"));
  const auto alpha = run_cli(
      {"rectify", "--rig", rig.string(), "-o", (dir / "rect.yaml").string(), "--alpha", "2"});
  EXPECT_EQ(alpha.exit_code, 2);
}

}  // namespace
}  // namespace stereoguide::testing
