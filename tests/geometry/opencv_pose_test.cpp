// OpenCV ↔ Eigen poses: matrix and Rodrigues forms agree, float input works, round trips exact.
#include "stereoguide/geometry/opencv_pose.hpp"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

namespace stereoguide {
namespace {

TEST(OpenCvPose, MatrixAndRodriguesFormsGiveTheSamePose) {
  const cv::Mat rvec = (cv::Mat_<double>(3, 1) << 0.3, -0.2, 0.9);
  const cv::Mat tvec = (cv::Mat_<double>(3, 1) << 0.1, -0.5, 2.0);
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  const Eigen::Isometry3d a = isometry_from_opencv(R, tvec);
  const Eigen::Isometry3d b = isometry_from_opencv(rvec, tvec);
  const Eigen::Isometry3d c = isometry_from_opencv(rvec.t(), tvec.t());  // row vectors
  EXPECT_TRUE(a.matrix().isApprox(b.matrix(), 1e-15));
  EXPECT_TRUE(a.matrix().isApprox(c.matrix(), 1e-15));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.translation()(i), tvec.at<double>(i));
    for (int j = 0; j < 3; ++j) EXPECT_EQ(a.linear()(i, j), R.at<double>(i, j));
  }
  // The angle-axis of the Eigen rotation is the Rodrigues vector.
  const Eigen::AngleAxisd aa(a.linear());
  const Eigen::Vector3d v = aa.angle() * aa.axis();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(v(i), rvec.at<double>(i), 1e-12);
}

TEST(OpenCvPose, FloatInputAndRoundTrip) {
  const cv::Mat rvec = (cv::Mat_<float>(3, 1) << 0.1f, 0.2f, -0.3f);
  const cv::Mat tvec = (cv::Mat_<float>(1, 3) << 1.f, 2.f, 3.f);
  const Eigen::Isometry3d T = isometry_from_opencv(rvec, tvec);
  EXPECT_NEAR(T.translation().z(), 3.0, 1e-7);
  const OpenCvPose back = opencv_from_isometry(T);
  ASSERT_EQ(back.R.type(), CV_64F);
  ASSERT_EQ(back.t.rows, 3);
  const Eigen::Isometry3d again = isometry_from_opencv(back.R, back.t);
  EXPECT_EQ(again.matrix(), T.matrix());  // exact: copies only
}

}  // namespace
}  // namespace stereoguide
