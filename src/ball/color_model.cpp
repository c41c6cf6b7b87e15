#include "stereoguide/ball/color_model.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "stereoguide/core/error.hpp"

namespace stereoguide::ball {
namespace {

// OpenCV's 8-bit HSV: H in [0, 180) (degrees / 2), S and V in [0, 255].
int to_cv_hue(double hue_deg) {
  double h = std::fmod(hue_deg, 360.0);
  if (h < 0) h += 360.0;
  return std::clamp(static_cast<int>(std::lround(h / 2.0)), 0, 180);
}

std::array<double, 3> contrast_for_colour(const cv::Vec3d& mean_bgr) {
  const double grey = (mean_bgr[0] + mean_bgr[1] + mean_bgr[2]) / 3.0;
  std::array<double, 3> w{mean_bgr[0] - grey, mean_bgr[1] - grey, mean_bgr[2] - grey};
  const double norm = std::max({std::abs(w[0]), std::abs(w[1]), std::abs(w[2])});
  if (norm > 0) {
    for (double& x : w) x /= norm;
  }
  return w;
}

}  // namespace

ColorModel::ColorModel(const HsvRange& range, const std::array<double, 3>& contrast_bgr)
    : kind_(ColorModelKind::hsv_range), range_(range), w_(contrast_bgr) {
  if (!(range.saturation_min >= 0 && range.saturation_min <= 1 && range.value_min >= 0 && range.value_min <= 1))
    throw Error("saturation_min and value_min must lie in [0, 1]", "ball colour model");
}

bool ColorModel::hue_in_range(double hue_deg) const {
  auto wrap = [](double h) {
    h = std::fmod(h, 360.0);
    return h < 0 ? h + 360.0 : h;
  };
  const double h = wrap(hue_deg), lo = wrap(range_.hue_min_deg), hi = wrap(range_.hue_max_deg);
  return lo <= hi ? (h >= lo && h <= hi) : (h >= lo || h <= hi);
}

std::optional<ColorModel> ColorModel::learn_hue_histogram(const cv::Mat& bgr, const cv::Mat& mask, int bins,
                                                          const HsvRange& floor) {
  SG_EXPECTS(bgr.type() == CV_8UC3 && mask.type() == CV_8UC1 && mask.size() == bgr.size() && bins > 1);
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat sv_ok;
  cv::inRange(hsv, cv::Scalar(0, floor.saturation_min * 255.0, floor.value_min * 255.0), cv::Scalar(180, 256, 256),
              sv_ok);
  cv::Mat use = sv_ok & mask;
  if (cv::countNonZero(use) < 20) return std::nullopt;
  ColorModel model(floor);
  model.kind_ = ColorModelKind::hue_histogram;
  const int channels[] = {0};
  const int hist_size[] = {bins};
  const float hue_range[] = {0.f, 180.f};
  const float* ranges[] = {hue_range};
  cv::calcHist(&hsv, 1, channels, use, model.hue_hist_, 1, hist_size, ranges);
  cv::normalize(model.hue_hist_, model.hue_hist_, 0, 255, cv::NORM_MINMAX);
  const cv::Scalar mean = cv::mean(bgr, use);
  model.w_ = contrast_for_colour(cv::Vec3d(mean[0], mean[1], mean[2]));
  model.mask_threshold_ = 40;
  return model;
}

std::optional<ColorModel> ColorModel::learn_hue_histogram_from_disc(const cv::Mat& bgr, const cv::Point2d& center_px,
                                                                    double radius_px, int bins, const HsvRange& floor,
                                                                    double shrink) {
  SG_EXPECTS(bgr.type() == CV_8UC3 && radius_px > 0 && shrink > 0);
  cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8UC1);
  // cv::circle takes fixed-point centres: 4 fractional bits keep the disc sub-pixel placed.
  constexpr int kShift = 4;
  cv::circle(mask, cv::Point(static_cast<int>(std::lround(center_px.x * 16)), static_cast<int>(std::lround(center_px.y * 16))),
             static_cast<int>(std::lround(shrink * radius_px * 16)), cv::Scalar(255), cv::FILLED, cv::LINE_8, kShift);
  return learn_hue_histogram(bgr, mask, bins, floor);
}

cv::Mat ColorModel::likelihood(const cv::Mat& bgr, const cv::Rect& roi) const {
  SG_EXPECTS(bgr.type() == CV_8UC3);
  const cv::Rect r = roi & cv::Rect(0, 0, bgr.cols, bgr.rows);
  cv::Mat hsv;
  cv::cvtColor(bgr(r), hsv, cv::COLOR_BGR2HSV);
  const double s_min = range_.saturation_min * 255.0, v_min = range_.value_min * 255.0;
  cv::Mat out;
  if (kind_ == ColorModelKind::hsv_range) {
    const int lo = to_cv_hue(range_.hue_min_deg), hi = to_cv_hue(range_.hue_max_deg);
    if (lo <= hi) {
      cv::inRange(hsv, cv::Scalar(lo, s_min, v_min), cv::Scalar(hi, 255, 255), out);
    } else {  // wraps through hue 0 (red)
      cv::Mat a, b;
      cv::inRange(hsv, cv::Scalar(lo, s_min, v_min), cv::Scalar(180, 255, 255), a);
      cv::inRange(hsv, cv::Scalar(0, s_min, v_min), cv::Scalar(hi, 255, 255), b);
      cv::bitwise_or(a, b, out);
    }
    return out;
  }
  const int channels[] = {0};
  const float hue_range[] = {0.f, 180.f};
  const float* ranges[] = {hue_range};
  cv::calcBackProject(&hsv, 1, channels, hue_hist_, out, ranges);
  cv::Mat sv_ok;
  cv::inRange(hsv, cv::Scalar(0, s_min, v_min), cv::Scalar(180, 256, 256), sv_ok);
  out &= sv_ok;
  return out;
}

cv::Mat ColorModel::mask(const cv::Mat& bgr, const cv::Rect& roi) const {
  return mask_from_likelihood(likelihood(bgr, roi));
}

cv::Mat ColorModel::mask_from_likelihood(const cv::Mat& l) const {
  if (kind_ == ColorModelKind::hsv_range) return l;
  cv::Mat m;
  cv::threshold(l, m, mask_threshold_ - 1, 255, cv::THRESH_BINARY);
  return m;
}

}  // namespace stereoguide::ball
