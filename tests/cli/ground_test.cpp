// `stereoguide ground` contract: kinematic mode writes ground_plane into the rig; bad input → exit 1.
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "support/test_support.hpp"

namespace stereoguide::testing {
namespace {

namespace fs = std::filesystem;

// A rig file by hand (DESIGN.md keys), independent of the library's writer.
void write_rig(const fs::path& p) {
  cv::FileStorage f(p.string(), cv::FileStorage::WRITE);
  f << "image_width" << 640 << "image_height" << 480;
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 536, 0, 320, 0, 536, 240, 0, 0, 1);
  f << "M1" << K << "D1" << cv::Mat::zeros(1, 5, CV_64F) << "M2" << K << "D2" << cv::Mat::zeros(1, 5, CV_64F);
  f << "R" << cv::Mat::eye(3, 3, CV_64F) << "T" << (cv::Mat_<double>(3, 1) << -0.12, 0, 0);
}

TEST(GroundCli, KinematicModeWritesGroundPlane) {
  ScratchDir dir;
  write_rig(dir / "rig.yaml");
  const auto out = dir / "out.yaml";
  const auto r = run_cli({"ground", "--rig", (dir / "rig.yaml").string(), "--height", "1.2", "--pitch-deg", "30", "-o",
                          out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["camera_height_m"].get<double>(), 1.2, 1e-12);
  cv::FileStorage f(out.string(), cv::FileStorage::READ);
  ASSERT_TRUE(f.isOpened());
  cv::Mat g, M1;
  f["ground_plane"] >> g;
  f["M1"] >> M1;
  ASSERT_EQ(g.total(), 4u);
  EXPECT_NEAR(g.at<double>(3), 1.2, 1e-9);
  // n = Rᵀ e_z for a camera pitched 30° down: (0, −cos 30°, −sin 30°).
  EXPECT_NEAR(g.at<double>(1), -std::cos(30 * M_PI / 180), 1e-9);
  EXPECT_NEAR(M1.at<double>(0, 0), 536, 1e-12);  // other keys unchanged
}

TEST(GroundCli, BadInputIsAnErrorAndWritesNothing) {
  ScratchDir dir;
  write_rig(dir / "rig.yaml");
  const auto out = dir / "out.yaml";
  const std::vector<std::vector<std::string>> cases = {
      {"--height", "-1", "--pitch-deg", "30"},
      {"--height", "1.2"},
      {"--board", "9x6", "--square", "0.025", "--left", (dir / "missing.png").string(), "--right", (dir / "missing.png").string()},
  };
  for (const auto& extra : cases) {
    std::vector<std::string> args{"ground", "--rig", (dir / "rig.yaml").string(), "-o", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args);
    EXPECT_NE(r.exit_code, 0) << extra[0];
    EXPECT_NE(r.err.find("error: "), std::string::npos);
    EXPECT_FALSE(fs::exists(out)) << extra[0];
  }
}

}  // namespace
}  // namespace stereoguide::testing
