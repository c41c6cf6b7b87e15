#include "stereoguide/ball/color_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "ball_scene.hpp"
#include "stereoguide/core/error.hpp"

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
  EXPECT_EQ(cv::countNonZero(m.mask(patch({20, 10, 200}), all)), 16);  // red, hue ≈ 357°
  EXPECT_EQ(cv::countNonZero(m.mask(patch({60, 10, 200}), all)),
            16);  // magenta-ish red, hue ≈ 345°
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

// The one-pass HSV box against OpenCV's own pipeline (cvtColor to 8-bit HSV, then inRange on
// the box, two ranges OR-ed when the hue wraps) on every 24-bit colour, for a wrapping red box, a
// green box and bounds that are rounding ties between even and odd (0.3 · 255 = 76.5,
// 0.7 · 255 = 178.5).
TEST(ColorModel, HsvBoxEqualsCvtColorAndInRangeOnEveryColour) {
  cv::Mat all(4096, 4096, CV_8UC3);
  for (int y = 0; y < all.rows; ++y) {
    auto* p = all.ptr<cv::Vec3b>(y);
    for (int x = 0; x < all.cols; ++x) {
      const int i = y * all.cols + x;
      p[x] = cv::Vec3b(static_cast<uchar>(i & 255), static_cast<uchar>((i >> 8) & 255),
                       static_cast<uchar>(i >> 16));
    }
  }
  cv::Mat hsv;
  cv::cvtColor(all, hsv, cv::COLOR_BGR2HSV);
  const cv::Rect full(0, 0, all.cols, all.rows);
  for (const HsvRange& range :
       {HsvRange{}, HsvRange{100, 140, 0.4, 0.2}, HsvRange{30, 90, 0.3, 0.7}}) {
    const double s_min = range.saturation_min * 255.0, v_min = range.value_min * 255.0;
    const double lo = std::lround(range.hue_min_deg / 2), hi = std::lround(range.hue_max_deg / 2);
    cv::Mat expected;
    if (lo <= hi) {
      cv::inRange(hsv, cv::Scalar(lo, s_min, v_min), cv::Scalar(hi, 255, 255), expected);
    } else {
      cv::Mat a, b;
      cv::inRange(hsv, cv::Scalar(lo, s_min, v_min), cv::Scalar(180, 255, 255), a);
      cv::inRange(hsv, cv::Scalar(0, s_min, v_min), cv::Scalar(hi, 255, 255), b);
      cv::bitwise_or(a, b, expected);
    }
    const cv::Mat got = ColorModel(range).mask(all, full);
    ASSERT_EQ(got.size(), expected.size());
    EXPECT_EQ(cv::countNonZero(got != expected), 0)
        << range.hue_min_deg << ".." << range.hue_max_deg;
    EXPECT_GT(cv::countNonZero(expected), 100000);  // the box is not empty
    // A region of interest gives the same pixels as the full image.
    const cv::Rect roi(1000, 2000, 333, 77);
    EXPECT_EQ(cv::countNonZero(ColorModel(range).mask(all, roi) != expected(roi)), 0);
  }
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
  cv::circle(ball_mask, cv::Point(static_cast<int>(c.x()), static_cast<int>(c.y())), r - 4, 255,
             -1);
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

// Black-box finding: a blue ball with --hue-min-deg 200 --hue-max-deg 260 was never found — the
// contrast for its edges stayed red's R − (G + B)/2, so a blue silhouette had none.
TEST(ColorModel, ContrastFollowsTheHueRangeSoOtherColoursHaveEdges) {
  const auto red = ColorModel(HsvRange{}).contrast_weights_bgr();
  EXPECT_EQ(red[0], -0.5);  // exactly: the default red path must stay bit-identical
  EXPECT_EQ(red[1], -0.5);
  EXPECT_EQ(red[2], 1.0);
  // A wide range has no colour to prefer; its middle (0..359: cyan) would make a red ball's edges
  // negative, so it keeps red's direction.
  for (const HsvRange wide : {HsvRange{0, 359, 0.45, 0.12}, HsvRange{0, 180, 0.45, 0.12}}) {
    const auto w = ColorModel(wide).contrast_weights_bgr();
    EXPECT_EQ(w[2], 1.0) << wide.hue_min_deg << ".." << wide.hue_max_deg;
    EXPECT_EQ(w[0], -0.5);
  }
  const ColorModel blue(HsvRange{200, 260, 0.45, 0.12});  // centre 230°
  const cv::Vec3b blue_ball(200, 30, 15), grey(120, 125, 130);
  EXPECT_GT(blue.contrast(blue_ball) - blue.contrast(grey), 80.0);
  EXPECT_NEAR(blue.contrast_weights_bgr()[0], 1.0, 1e-9);
  const ColorModel green(HsvRange{100, 140, 0.4, 0.2});
  EXPECT_GT(green.contrast(cv::Vec3b(10, 200, 10)) - green.contrast(grey), 80.0);
  // An explicit direction is kept.
  const ColorModel given(HsvRange{200, 260}, std::array<double, 3>{0.1, 0.2, -0.3});
  EXPECT_DOUBLE_EQ(given.contrast_weights_bgr()[2], -0.3);
}

// 0..360 is every hue; wrapping 360 to 0 made it the single hue 0 (red only).
TEST(ColorModel, FullHueCircleAdmitsEveryHueAndNonFiniteBoundsAreErrors) {
  const ColorModel all(HsvRange{0, 360, 0.45, 0.12});
  const cv::Rect r(0, 0, 4, 4);
  for (const cv::Scalar& c : {cv::Scalar(20, 10, 200), cv::Scalar(10, 200, 10),
                              cv::Scalar(200, 30, 15), cv::Scalar(10, 200, 200)})
    EXPECT_EQ(cv::countNonZero(all.mask(patch(c), r)), 16) << c;
  EXPECT_EQ(cv::countNonZero(all.mask(patch({120, 120, 130}), r)),
            0);  // still the saturation floor
  EXPECT_TRUE(all.hue_in_range(123));
  EXPECT_THROW(ColorModel(HsvRange{std::nan(""), 20}), Error);
  EXPECT_THROW(ColorModel(HsvRange{0, INFINITY}), Error);
}

}  // namespace
}  // namespace stereoguide::ball::testing
