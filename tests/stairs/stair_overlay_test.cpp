// The overlay (stairs/stair_overlay.hpp) draws what was found where it was found.
#include "stereoguide/stairs/stair_overlay.hpp"

#include <gtest/gtest.h>

#include "stereoguide/stairs/stair_detector.hpp"

namespace sg = stereoguide;

TEST(StairOverlay, DrawsTheBaselineAndLeavesTheInputAlone) {
  const cv::Mat img(240, 320, CV_8UC3, cv::Scalar(100, 100, 100));
  const cv::Mat before = img.clone();
  sg::stairs::StairObservation obs;
  obs.found = true;
  obs.candidate_px = cv::Rect(50, 60, 200, 120);
  obs.baseline_px = sg::stairs::LineSegmentPx{{80, 150}, {220, 150}};
  obs.combined.distance_m = 2.0;
  const cv::Mat out = sg::stairs::draw_stair_overlay(img, obs);
  ASSERT_EQ(out.size(), img.size());
  ASSERT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(img, before, cv::NORM_INF), 0);
  const cv::Vec3b on_line = out.at<cv::Vec3b>(150, 150);  // red baseline (BGR)
  EXPECT_GT(on_line[2], 200);
  EXPECT_LT(on_line[0], 60);
  const cv::Vec3b box = out.at<cv::Vec3b>(120, 50);  // candidate box edge, cyan
  EXPECT_GT(box[0], 200);
  EXPECT_GT(box[1], 200);
  EXPECT_EQ(out.at<cv::Vec3b>(200, 300), cv::Vec3b(100, 100, 100));  // untouched elsewhere
}
