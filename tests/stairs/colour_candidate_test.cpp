// The colour candidate stage (stairs/colour_candidate.hpp) on drawn images.
#include "stereoguide/stairs/colour_candidate.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace sg = stereoguide;

namespace {
const cv::Scalar kGreenBgr(50, 165, 40), kRedBgr(20, 25, 190), kGreyBgr(120, 125, 128);
}

TEST(ColourCandidate, TheLargestBlobOfTheColourWithItsMargin) {
  cv::Mat img(480, 640, CV_8UC3, kGreyBgr);
  cv::rectangle(img, cv::Rect(200, 220, 180, 90), kGreenBgr, cv::FILLED);
  cv::rectangle(img, cv::Rect(40, 40, 40, 30), kGreenBgr, cv::FILLED);  // smaller
  const auto c = sg::stairs::find_colour_candidate(img, {});
  ASSERT_TRUE(c) << c.message();
  EXPECT_EQ(c->blob_px, cv::Rect(200, 220, 180, 90));
  EXPECT_EQ(c->blob.area_px, 180 * 90);
  const int m = sg::stairs::kCandidateMarginPx;
  EXPECT_EQ(c->region, cv::Rect(200 - m, 220 - m, 180 + 2 * m, 90 + 2 * m));
  ASSERT_EQ(c->blob_mask.size(), c->region.size());
  EXPECT_EQ(cv::countNonZero(c->blob_mask), 180 * 90);
  EXPECT_EQ(c->blob_mask.at<unsigned char>(m, m), 255);
  EXPECT_EQ(c->blob_mask.at<unsigned char>(m - 1, m), 0);
}

TEST(ColourCandidate, NoRegionOfTheColourIsAFailureWithItsReason) {
  cv::Mat img(480, 640, CV_8UC3, kGreyBgr);
  cv::rectangle(img, cv::Rect(200, 220, 180, 90), kRedBgr, cv::FILLED);
  auto c = sg::stairs::find_colour_candidate(img, {});
  ASSERT_FALSE(c);
  EXPECT_EQ(c.reason(), sg::FailureKind::not_found);
  EXPECT_EQ(c.message(), "no region of the stair colour");
  // Too small a blob of the colour is none either.
  cv::rectangle(img, cv::Rect(10, 10, 12, 12), kGreenBgr, cv::FILLED);
  EXPECT_FALSE(sg::stairs::find_colour_candidate(img, {}));
}

TEST(ColourCandidate, AHueRangeThroughZeroFindsRed) {
  cv::Mat img(480, 640, CV_8UC3, kGreyBgr);
  cv::rectangle(img, cv::Rect(300, 250, 120, 60), kRedBgr, cv::FILLED);
  sg::stairs::StairOptions o;
  o.hsv_low = {170, 70, 30};
  o.hsv_high = {10, 255, 255};
  const auto c = sg::stairs::find_colour_candidate(img, o);
  ASSERT_TRUE(c) << c.message();
  EXPECT_EQ(c->blob_px, cv::Rect(300, 250, 120, 60));
  // The mask itself: red inside, nothing on the grey.
  const cv::Mat m = sg::stairs::colour_mask(img, o.hsv_low, o.hsv_high);
  EXPECT_EQ(cv::countNonZero(m), 120 * 60);
}
