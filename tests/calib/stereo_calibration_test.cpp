#include "stereoguide/calib/stereo_calibration.hpp"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "calib/sample_corners.hpp"

namespace stereoguide::calib {
namespace {

using stereoguide::testing::sample_board;
using stereoguide::testing::sample_corners;

TEST(SampleSet, AllThirteenPairsDetected) {
  const auto& set = sample_corners();
  EXPECT_EQ(set.pairs.size(), 13u);
  EXPECT_TRUE(set.skipped.empty());
  EXPECT_EQ(set.image_size, cv::Size(640, 480));
}

TEST(OpenCvMethod, MatchesReferenceRms) {
  const auto cal = calibrate_stereo(sample_corners(), sample_board(), CalibrationMethod::opencv);
  // tests/data/opencv-samples/README.md: 0.408 / 0.458 / 0.447 px with OpenCV 4.6.
  EXPECT_NEAR(cal.left.rms_px, 0.408, 0.005);
  EXPECT_NEAR(cal.right.rms_px, 0.458, 0.005);
  EXPECT_NEAR(cal.rms_stereo_px, 0.447, 0.005);
  std::cout << "opencv: " << cal.left.rms_px << " " << cal.right.rms_px << " " << cal.rms_stereo_px
            << " baseline " << cal.rig.baseline_m() << "\n";
  for (const auto& p : cal.left.parameters)
    std::cout << p.name << " " << p.value << " +- " << p.sigma.value_or(-1) << "\n";
}

TEST(EkfMethod, CloseToOpenCv) {
  const auto ocv = calibrate_stereo(sample_corners(), sample_board(), CalibrationMethod::opencv);
  const auto ekf = calibrate_stereo(sample_corners(), sample_board(), CalibrationMethod::ekf);
  std::cout << "ekf: " << ekf.left.rms_px << " " << ekf.right.rms_px << " " << ekf.rms_stereo_px
            << " baseline " << ekf.rig.baseline_m() << " passes " << ekf.ekf_passes << "\n";
  for (const auto& p : ekf.left.parameters)
    std::cout << p.name << " " << p.value << " +- " << p.sigma.value_or(-1) << "\n";
  for (const auto& p : ekf.right.parameters)
    std::cout << p.name << " " << p.value << " +- " << p.sigma.value_or(-1) << "\n";
  EXPECT_LT(ekf.rms_stereo_px, 1.02 * ocv.rms_stereo_px);
}

}  // namespace
}  // namespace stereoguide::calib

namespace stereoguide::calib {
namespace {

// `--method opencv` is OpenCV's own recipe on the same corners: identical numbers.
TEST(OpenCvMethod, IdenticalToDirectOpenCvCalls) {
  const auto& set = stereoguide::testing::sample_corners();
  std::vector<std::vector<cv::Point3f>> obj(set.pairs.size(),
                                            stereoguide::testing::sample_board().object_points());
  std::vector<std::vector<cv::Point2f>> ql, qr;
  for (const auto& p : set.pairs) {
    ql.push_back(p.q_left);
    qr.push_back(p.q_right);
  }
  cv::Mat K1, D1, K2, D2, R, T, E, F;
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(obj, ql, set.image_size, K1, D1, rv, tv);
  cv::calibrateCamera(obj, qr, set.image_size, K2, D2, rv, tv);
  const double rms = cv::stereoCalibrate(obj, ql, qr, K1, D1, K2, D2, set.image_size, R, T, E, F,
                                         cv::CALIB_FIX_INTRINSIC);
  const auto cal =
      calibrate_stereo(set, stereoguide::testing::sample_board(), CalibrationMethod::opencv);
  EXPECT_EQ(cal.rms_stereo_px, rms);
  EXPECT_EQ(cal.rig.left.fx, K1.at<double>(0, 0));
  EXPECT_EQ(cal.rig.right.cy, K2.at<double>(1, 2));
  EXPECT_EQ(cal.rig.left.dist[4], D1.at<double>(4));
  EXPECT_EQ(cal.rig.T_right_left.translation().x(), T.at<double>(0));
  EXPECT_EQ(cal.rig.T_right_left.linear()(1, 2), R.at<double>(1, 2));
}

}  // namespace
}  // namespace stereoguide::calib
