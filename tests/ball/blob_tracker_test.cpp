// Image-plane ball pieces (blob_tracker.hpp) against OpenCV: the ellipse fit against cv::fitEllipse
// (the same estimator) and cv::fitEllipseDirect (what refine_blob called before; a different one).
#include "stereoguide/ball/blob_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

namespace stereoguide::ball::testing {
namespace {

// Major semi-axis, minor semi-axis and the major axis' direction (degrees mod 180) of a
// RotatedRect whose width lies along its angle.
struct Axes {
  double major, minor, major_deg;
};
Axes axes_of(const cv::RotatedRect& e) {
  const bool width_major = e.size.width >= e.size.height;
  double deg = std::fmod(e.angle + (width_major ? 0.0 : 90.0), 180.0);
  if (deg < 0) deg += 180.0;
  return {0.5 * std::max(e.size.width, e.size.height), 0.5 * std::min(e.size.width, e.size.height),
          deg};
}

TEST(FitEllipse, AgreesWithOpenCvOnNoisyEllipses) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.2);
  int cases = 0;
  for (double a : {15.0, 37.0}) {
    for (double ratio : {0.8, 0.97}) {
      for (double theta_deg : {0.0, 25.0, 110.0}) {
        const double th = theta_deg * std::numbers::pi / 180.0, b = ratio * a;
        const Eigen::Vector2d c(320.3, 211.7);
        std::vector<Eigen::Vector2d> pts;
        std::vector<cv::Point2f> cv_pts;
        for (int k = 0; k < 180; ++k) {
          const double t = 2 * std::numbers::pi * k / 180;
          const Eigen::Vector2d local(a * std::cos(t) + noise(rng), b * std::sin(t) + noise(rng));
          const Eigen::Vector2d p =
              c + Eigen::Vector2d(std::cos(th) * local.x() - std::sin(th) * local.y(),
                                  std::sin(th) * local.x() + std::cos(th) * local.y());
          pts.push_back(p);
          cv_pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
        }
        const auto ours = fit_ellipse(pts);
        ASSERT_TRUE(ours);
        const cv::RotatedRect ref = cv::fitEllipse(cv_pts), direct = cv::fitEllipseDirect(cv_pts);
        EXPECT_NEAR(ours->center.x, ref.center.x, 2e-3);
        EXPECT_NEAR(ours->center.y, ref.center.y, 2e-3);
        const Axes o = axes_of(*ours), r = axes_of(ref), d = axes_of(direct);
        EXPECT_NEAR(o.major, r.major, 2e-3);
        EXPECT_NEAR(o.minor, r.minor, 2e-3);
        // The direct fit: same centre, axes within the two estimators' difference at 0.2 px noise.
        EXPECT_NEAR(ours->center.x, direct.center.x, 2e-3);
        EXPECT_NEAR(ours->center.y, direct.center.y, 2e-3);
        EXPECT_NEAR(o.major, d.major, 0.02);
        EXPECT_NEAR(o.minor, d.minor, 0.02);
        // And both near the truth (the axis direction only where the ellipse is not a near-circle).
        EXPECT_NEAR(o.major, a, 0.1);
        EXPECT_NEAR(o.minor, b, 0.1);
        if (ratio < 0.9) {
          const double d = std::abs(o.major_deg - r.major_deg);
          EXPECT_LT(std::min(d, 180.0 - d), 0.01);
          const double dt = std::abs(o.major_deg - std::fmod(theta_deg, 180.0));
          EXPECT_LT(std::min(dt, 180.0 - dt), 1.0);
        }
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 12);
}

TEST(FitEllipse, ExactOnExactPointsAndOnIntegerContours) {
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k < 40; ++k) {
    const double t = 2 * std::numbers::pi * k / 40;
    pts.emplace_back(100.25 + 20 * std::cos(t), 50.5 + 12 * std::sin(t));
  }
  const auto e = fit_ellipse(pts);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->center.x, 100.25, 1e-4);
  EXPECT_NEAR(e->center.y, 50.5, 1e-4);
  const Axes a = axes_of(*e);
  EXPECT_NEAR(a.major, 20, 1e-4);
  EXPECT_NEAR(a.minor, 12, 1e-4);
  EXPECT_LT(std::min(a.major_deg, 180 - a.major_deg), 1e-3);
  // A filled disc's outer contour (what find_blobs fits): the same ellipse as cv::fitEllipse.
  cv::Mat mask = cv::Mat::zeros(120, 120, CV_8UC1);
  cv::circle(mask, {61, 58}, 23, 255, cv::FILLED);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_EQ(contours.size(), 1u);
  std::vector<Eigen::Vector2d> contour;
  for (const auto& p : contours[0]) contour.emplace_back(p.x, p.y);
  const auto ours = fit_ellipse(contour);
  ASSERT_TRUE(ours);
  const cv::RotatedRect ref = cv::fitEllipse(contours[0]);
  EXPECT_NEAR(ours->center.x, ref.center.x, 2e-3);
  EXPECT_NEAR(ours->center.y, ref.center.y, 2e-3);
  EXPECT_NEAR(axes_of(*ours).major, axes_of(ref).major, 2e-3);
  EXPECT_NEAR(axes_of(*ours).minor, axes_of(ref).minor, 2e-3);
}

TEST(FitEllipse, RejectsDegenerateInput) {
  EXPECT_FALSE(fit_ellipse({{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {6, 6}}));  // a line
  EXPECT_FALSE(fit_ellipse({{0, 0}, {1, 0}, {0, 1}}));                                  // too few
}

}  // namespace
}  // namespace stereoguide::ball::testing
