#include "stereoguide/features/edges.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace sgf = stereoguide::features;

namespace {
// Anti-aliased step edge: pixel value = area fraction on the bright side of n·q = c (16×16
// supersampling), dark 60, bright 180.
cv::Mat step_image(const Eigen::Vector2d& n, double c, int w = 200, int h = 160) {
  cv::Mat img(h, w, CV_8U);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      int inside = 0;
      for (int a = 0; a < 16; ++a)
        for (int b = 0; b < 16; ++b) {
          const Eigen::Vector2d q(u - 0.5 + (a + 0.5) / 16, v - 0.5 + (b + 0.5) / 16);
          inside += n.dot(q) > c;
        }
      img.at<unsigned char>(v, u) = cv::saturate_cast<unsigned char>(60 + 120.0 * inside / 256.0);
    }
  return img;
}
}  // namespace

TEST(Edges, RegionMatchesFullFrameCanny) {
  const Eigen::Vector2d n = Eigen::Vector2d(0.3, 1.0).normalized();
  cv::Mat img = step_image(n, 90);
  cv::circle(img, {60, 40}, 15, cv::Scalar(220), -1);
  const cv::Rect roi(30, 20, 120, 100);
  const cv::Mat e = sgf::canny_edges_in_region(img, roi);
  sgf::EdgeOptions o;
  cv::Mat s, full;
  cv::GaussianBlur(img, s, cv::Size(0, 0), o.gaussian_sigma_px, o.gaussian_sigma_px,
                   cv::BORDER_REPLICATE);
  cv::Canny(s, full, o.canny_low, o.canny_high, 3, true);
  const cv::Mat inner_diff = e(roi) != full(roi);
  EXPECT_EQ(cv::countNonZero(inner_diff), 0);
  cv::Mat outside = e.clone();
  outside(roi).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0);
  EXPECT_GT(cv::countNonZero(e), 100);
}

TEST(Edges, SubpixelPointsLieOnTheTrueEdge) {
  for (double c : {80.0, 80.25, 80.5, 80.75}) {
    const Eigen::Vector2d n = Eigen::Vector2d(0.2, 1.0).normalized();
    const cv::Mat img = step_image(n, c);
    const cv::Rect roi(10, 10, 180, 140);
    const cv::Mat e = sgf::canny_edges_in_region(img, roi);
    const auto pts = sgf::subpixel_edge_points(img, e, roi);
    ASSERT_GT(pts.size(), 100u);
    double sum = 0, sum_abs_int = 0;
    for (const auto& p : pts) {
      sum += n.dot(p.q_px) - c;
      sum_abs_int += std::abs(n.dot(p.q_px.array().round().matrix()) - c);
      EXPECT_GT(p.gradient_dir.dot(n), 0.95);
    }
    const double mean = sum / pts.size();
    EXPECT_LT(std::abs(mean), 0.06) << "c " << c;
    // The integer Canny pixels are worse than the sub-pixel positions.
    EXPECT_LT(std::abs(mean), sum_abs_int / pts.size());
  }
}

TEST(Edges, OnePassCannyAndSubpixelEqualTheTwoSteps) {
  const Eigen::Vector2d n = Eigen::Vector2d(0.3, 1.0).normalized();
  cv::Mat img = step_image(n, 90.3);
  cv::circle(img, {60, 40}, 15, cv::Scalar(220), -1);
  const cv::Rect roi(30, 20, 120, 100);
  cv::Mat edges;
  const auto pts = sgf::canny_subpixel_edge_points(img, roi, {}, &edges);
  const cv::Mat e = sgf::canny_edges_in_region(img, roi);
  EXPECT_EQ(cv::countNonZero(edges != e), 0);
  const auto ref = sgf::subpixel_edge_points(img, e, roi);
  ASSERT_EQ(pts.size(), ref.size());
  ASSERT_GT(pts.size(), 100u);
  double max_d = 0;
  for (std::size_t k = 0; k < pts.size(); ++k)
    max_d = std::max(max_d, (pts[k].q_px - ref[k].q_px).norm());
  // Same positions (the gradients differ only in the border mode, outside the region's margin).
  EXPECT_LT(max_d, 1e-6);
}
