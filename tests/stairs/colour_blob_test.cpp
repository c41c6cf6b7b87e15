// The stair detector's fast blob choice must give exactly what connectedComponentsWithStats and
// the largest-area choice gave (stairs/colour_blob.hpp): random and tie-constructed masks.
#include "stereoguide/stairs/colour_blob.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

namespace sg = stereoguide;

namespace {

// Index of the component that the pre-optimisation detector chose: largest area, first label
// on ties (label 0 is the background).
int opencv_choice(const cv::Mat& mask, cv::Mat& labels, cv::Mat& stats) {
  cv::Mat centroids;
  const int n =
      cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S, cv::CCL_GRANA);
  int best = -1;
  for (int l = 1; l < n; ++l)
    if (best < 0 || stats.at<int>(l, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA))
      best = l;
  return best;
}

void expect_same_choice(const cv::Mat& mask, const std::string& what) {
  cv::Mat labels, stats;
  const int best = opencv_choice(mask, labels, stats);
  const auto blob = sg::stairs::largest_blob(mask);
  ASSERT_EQ(best < 0, !blob.has_value()) << what;
  if (!blob) return;
  EXPECT_EQ(blob->area_px, stats.at<int>(best, cv::CC_STAT_AREA)) << what;
  EXPECT_EQ(
      blob->bbox,
      cv::Rect(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
               stats.at<int>(best, cv::CC_STAT_WIDTH), stats.at<int>(best, cv::CC_STAT_HEIGHT)))
      << what;
  cv::Mat painted = cv::Mat::zeros(mask.size(), CV_8U);
  sg::stairs::paint_blob(*blob, painted, {0, 0});
  EXPECT_EQ(cv::countNonZero(painted != (labels == best)), 0) << what;
}

}  // namespace

TEST(ColourBlob, LargestBlobEqualsConnectedComponentsChoice) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 90), cols = 1 + static_cast<int>(rng() % 120);
    cv::Mat mask(rows, cols, CV_8U);
    if (trial % 3 == 0) {
      // Sparse noise: many tiny components, many ties.
      cv::randu(mask, 0, 256);
      mask = mask > 200 + static_cast<int>(rng() % 50);
    } else {
      // Blobs: smoothed noise, thresholded.
      cv::Mat f(rows, cols, CV_32F);
      cv::randn(f, 0, 1);
      cv::GaussianBlur(f, f, cv::Size(0, 0), 1 + (rng() % 4));
      mask = f > 0.05 * static_cast<double>(rng() % 5);
    }
    expect_same_choice(mask, "trial " + std::to_string(trial));
  }
  // Ties whose label order differs from pixel raster order: (1, 0) comes before (0, 5) in
  // OpenCV's 2×2-block order.
  cv::Mat tie = cv::Mat::zeros(6, 10, CV_8U);
  tie.at<unsigned char>(1, 0) = 255;
  tie.at<unsigned char>(0, 5) = 255;
  expect_same_choice(tie, "block-order tie");
  cv::Mat tie2 = cv::Mat::zeros(8, 12, CV_8U);
  tie2(cv::Rect(6, 0, 2, 2)).setTo(255);
  tie2(cv::Rect(0, 1, 2, 2)).setTo(255);  // starts a row later but in an earlier block column
  expect_same_choice(tie2, "square tie");
  expect_same_choice(cv::Mat::zeros(5, 5, CV_8U), "empty");
  // Connectivity: diagonal neighbours join, a gap of one pixel does not.
  cv::Mat diag = cv::Mat::zeros(4, 6, CV_8U);
  diag.at<unsigned char>(0, 0) = diag.at<unsigned char>(1, 1) = diag.at<unsigned char>(2, 2) = 255;
  diag.at<unsigned char>(0, 4) = diag.at<unsigned char>(0, 5) = 255;
  const auto d = sg::stairs::largest_blob(diag);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->area_px, 3);
  expect_same_choice(diag, "diagonal");
}
