#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "ball_scene.hpp"
#include "stereoguide/ball/color_model.hpp"

namespace stereoguide::ball::testing {
namespace {

cv::Mat patch(const cv::Scalar& bgr) { return cv::Mat(4, 4, CV_8UC3, bgr); }

TEST(ColorModel, RedHueRangeWrapsThroughZero) {
  const ColorModel m;  // 340°..20°
  EXPECT_TRUE(m.hue_in_range(350));
  EXPECT_TRUE(m.hue_in_range(5));
  EXPECT_TRUE(m.hue_in_range(-10));
  EXPECT_FALSE(m.hue_in_range(180));
  EXPECT_FALSE(m.hue_in_range(30));
  const cv::Rect all(0, 0, 4, 4);
  EXPECT_EQ(cv::countNonZero(m.mask(patch({20, 10, 200}), all)), 16);   // red, hue ≈ 357°
  EXPECT_EQ(cv::countNonZero(m.mask(patch({60, 10, 200}), all)), 16);   // magenta-ish red, hue ≈ 345°
  EXPECT_EQ(cv::countNonZero(m.mask(patch({10, 50, 200}), all)), 16);   // orange-red, hue ≈ 12°
  EXPECT_EQ(cv::countNonZero(m.mask(patch({10, 200, 10}), all)), 0);    // green
  EXPECT_EQ(cv::countNonZero(m.mask(patch({120, 120, 130}), all)), 0);  // grey: low saturation
  EXPECT_EQ(cv::countNonZero(m.mask(patch({2, 1, 20}), all)), 0);       // too dark
}

TEST(ColorModel, NonWrappingRangeForOtherColours) {
  const ColorModel m(HsvRange{100, 140, 0.4, 0.2});  // green
  EXPECT_EQ(cv::countNonZero(m.mask(patch({10, 200, 10}), cv::Rect(0, 0, 4, 4))), 16);
  EXPECT_EQ(cv::countNonZero(m.mask(patch({20, 10, 200}), cv::Rect(0, 0, 4, 4))), 0);
}

TEST(ColorModel, ContrastIsLinearInPixelMixing) {
  const ColorModel m;
  const cv::Vec3b ball(15, 20, 200), bg(110, 125, 140);
  for (double a : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    cv::Vec3b mix;
    for (int c = 0; c < 3; ++c) mix[c] = cv::saturate_cast<uchar>(a * ball[c] + (1 - a) * bg[c]);
    EXPECT_NEAR(m.contrast(mix), a * m.contrast(ball) + (1 - a) * m.contrast(bg), 1.0);
  }
}

TEST(ColorModel, HueHistogramLearntOnARenderedBallSeparatesBallFromFloor) {
  const StereoRig rig = ball_test_rig();
  const auto scene = ball_scene(ball_in_view(1.0, 0.0, 0.0));
  const auto img = render_around_spheres(scene, rig, ball_test_pose(), ball_render_options(1), 60);
  const Eigen::Vector2d c(rig.left.cx, rig.left.cy);
  const int r = static_cast<int>(rig.left.fx * 0.05 / 1.0);
  cv::Mat ball_mask = cv::Mat::zeros(img.left.size(), CV_8UC1);
  cv::circle(ball_mask, cv::Point(static_cast<int>(c.x()), static_cast<int>(c.y())), r - 4, 255, -1);
  const auto model = ColorModel::learn_hue_histogram(img.left, ball_mask);
  ASSERT_TRUE(model);
  EXPECT_EQ(model->kind(), ColorModelKind::hue_histogram);
  const cv::Mat mask = model->mask(img.left, cv::Rect(0, 0, img.left.cols, img.left.rows));
  cv::Mat outside;
  cv::circle(outside = cv::Mat(img.left.size(), CV_8UC1, cv::Scalar(255)),
             cv::Point(static_cast<int>(c.x()), static_cast<int>(c.y())), r + 4, 0, -1);
  EXPECT_GT(cv::countNonZero(mask & ball_mask), 0.95 * cv::countNonZero(ball_mask));
  EXPECT_LT(cv::countNonZero(mask & outside), 10);
  // Contrast direction learnt from the ball's colour: red dominant.
  EXPECT_GT(model->contrast_weights_bgr()[2], 0.9);
}

}  // namespace
}  // namespace stereoguide::ball::testing
