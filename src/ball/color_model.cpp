#include "stereoguide/ball/color_model.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>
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

// OpenCV's 8-bit BGR→HSV in fixed point (12 fractional bits), whose rounding the one-pass box
// test reproduces exactly: S = round(255 · (max − min) / max), H = round(30 · h′) with h′ the
// hexcone sector coordinate in [−1, 5), negative hues wrapped by +180.
constexpr int kHsvShift = 12;

struct HsvTables {
  std::array<int, 256> sdiv{}, hdiv{};  // round(255·2¹²/v), round(180·2¹²/(6 d)); 0 at 0
  HsvTables() {
    for (int i = 1; i < 256; ++i) {
      sdiv[static_cast<std::size_t>(i)] =
          static_cast<int>(std::lrint((255 << kHsvShift) / static_cast<double>(i)));
      hdiv[static_cast<std::size_t>(i)] =
          static_cast<int>(std::lrint((180 << kHsvShift) / (6.0 * i)));
    }
  }
};
const HsvTables& hsv_tables() {
  static const HsvTables t;
  return t;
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

bool covers_all_hues(const HsvRange& r) { return r.hue_max_deg - r.hue_min_deg >= 360.0; }

// The contrast direction of the fully saturated colour at the middle of the hue interval (through
// 0 when it wraps): red's is R − (G + B)/2; a blue ball's must weigh B, or its edges have no
// contrast and every silhouette is rejected. A wide interval has no colour to prefer (its middle
// may be the ball's complement: 0..359 centres on cyan, which makes a red ball's edges negative),
// so beyond a third of the hue circle the red default stays.
std::array<double, 3> contrast_for_hue_range(const HsvRange& r) {
  constexpr std::array<double, 3> kRed{-0.5, -0.5, 1.0};
  if (covers_all_hues(r)) return kRed;
  auto wrap = [](double h) {
    h = std::fmod(h, 360.0);
    return h < 0 ? h + 360.0 : h;
  };
  const double lo = wrap(r.hue_min_deg), hi = wrap(r.hue_max_deg);
  const double span = lo <= hi ? hi - lo : hi - lo + 360.0;
  if (span > 120.0) return kRed;
  const double h = wrap(lo + 0.5 * span) / 60.0;  // hexcone sector coordinate
  // RGB of hue h at S = V = 1: a channel is 1 within one sector of its primary (R 0, G 2, B 4),
  // falls linearly to 0 over the next: clamp(2 − d), d the circular sector distance.
  auto channel = [h](double primary) {
    double d = std::fmod(std::abs(h - primary), 6.0);
    d = std::min(d, 6.0 - d);
    return std::clamp(2.0 - d, 0.0, 1.0);
  };
  const double b = channel(4.0), g = channel(2.0), red = channel(0.0);
  // 3c − Σc, then scaled to a largest weight of 1: exact for the primaries (red: −0.5, −0.5, 1).
  const double sum = b + g + red;
  std::array<double, 3> w{3 * b - sum, 3 * g - sum, 3 * red - sum};
  const double norm = std::max({std::abs(w[0]), std::abs(w[1]), std::abs(w[2])});
  if (norm > 0) {
    for (double& x : w) x /= norm;
  }
  return w;
}

}  // namespace

ColorModel::ColorModel(const HsvRange& range,
                       const std::optional<std::array<double, 3>>& contrast_bgr)
    : kind_(ColorModelKind::hsv_range), range_(range) {
  if (!(range.saturation_min >= 0 && range.saturation_min <= 1 && range.value_min >= 0 &&
        range.value_min <= 1))
    throw Error("saturation_min and value_min must lie in [0, 1]", "ball colour model");
  if (!std::isfinite(range.hue_min_deg) || !std::isfinite(range.hue_max_deg))
    throw Error("hue bounds must be finite (degrees)", "ball colour model");
  w_ = contrast_bgr ? *contrast_bgr : contrast_for_hue_range(range);
  // 0..360 (or any interval of 360° or more) is every hue; wrapping its end to 0 would keep only
  // red.
  hue_lo_ = covers_all_hues(range) ? 0 : to_cv_hue(range.hue_min_deg);
  hue_hi_ = covers_all_hues(range) ? 180 : to_cv_hue(range.hue_max_deg);
  // cv::inRange rounds scalar bounds to the nearest integer (ties to even), as lrint does.
  const int s_lo = static_cast<int>(std::lrint(range.saturation_min * 255.0));
  const int v_lo = static_cast<int>(std::lrint(range.value_min * 255.0));
  prefilter_value_ = static_cast<std::uint16_t>(std::clamp(v_lo, 0, 255));
  prefilter_saturation_ = static_cast<std::uint16_t>(std::clamp(s_lo - 1, 0, 255));
  const auto& t = hsv_tables();
  for (int v = 0; v < 256; ++v) {
    std::uint16_t m = 256;
    if (v >= v_lo) {
      // S grows with the chroma max − min at fixed V: the first chroma that reaches s_lo.
      for (int d = 0; d <= v; ++d) {
        if (((d * t.sdiv[static_cast<std::size_t>(v)] + (1 << (kHsvShift - 1))) >> kHsvShift) >=
            s_lo) {
          m = static_cast<std::uint16_t>(d);
          break;
        }
      }
    }
    min_chroma_[static_cast<std::size_t>(v)] = m;
  }
}

void ColorModel::box_likelihood(const cv::Mat& bgr_roi, cv::Mat& out) const {
  out.create(bgr_roi.size(), CV_8UC1);
  const auto& t = hsv_tables();
  const bool wraps = hue_lo_ > hue_hi_;  // red: [lo, 180) ∪ [0, hi]
  auto classify = [&](const uchar* p) -> uchar {
    const int b = p[0], g = p[1], r = p[2];
    const int v = std::max({b, g, r});
    const int diff = v - std::min({b, g, r});
    if (diff < min_chroma_[static_cast<std::size_t>(v)]) return 0;  // value and saturation floor
    int h = v == r ? g - b : (v == g ? b - r + 2 * diff : r - g + 4 * diff);
    h = (h * t.hdiv[static_cast<std::size_t>(diff)] + (1 << (kHsvShift - 1))) >> kHsvShift;
    if (h < 0) h += 180;
    const bool in = wraps ? (h >= hue_lo_ || h <= hue_hi_) : (h >= hue_lo_ && h <= hue_hi_);
    return in ? 255 : 0;
  };
  for (int y = 0; y < bgr_roi.rows; ++y) {
    const uchar* p = bgr_roi.ptr<uchar>(y);
    uchar* o = out.ptr<uchar>(y);
    int x = 0;
#if CV_SIMD128
    // 16 pixels at a time, a necessary condition first: V ≥ v_lo and 255 (max − min) ≥
    // (s_lo − 1) V — S = round(255 (max − min) / V) to within 0.04, so every pixel with S ≥ s_lo
    // passes. Most background pixels (grey, dark) fail it in all 16 lanes; any other group of 16 is
    // classified exactly, pixel by pixel.
    const cv::v_uint16x8 v_lo = cv::v_setall_u16(prefilter_value_),
                         s_lo = cv::v_setall_u16(prefilter_saturation_),
                         k255 = cv::v_setall_u16(255);
    for (; x + 16 <= bgr_roi.cols; x += 16, p += 48) {
      cv::v_uint8x16 b, g, r;
      cv::v_load_deinterleave(p, b, g, r);
      const cv::v_uint8x16 vmax = cv::v_max(b, cv::v_max(g, r)),
                           vmin = cv::v_min(b, cv::v_min(g, r));
      cv::v_uint16x8 v0, v1, d0, d1;
      cv::v_expand(vmax, v0, v1);
      cv::v_expand(vmax - vmin, d0, d1);
      const cv::v_uint16x8 pass0 =
          (v0 >= v_lo) & (cv::v_mul_wrap(d0, k255) >= cv::v_mul_wrap(v0, s_lo));
      const cv::v_uint16x8 pass1 =
          (v1 >= v_lo) & (cv::v_mul_wrap(d1, k255) >= cv::v_mul_wrap(v1, s_lo));
      if (!cv::v_check_any(pass0 | pass1)) {
        cv::v_store(o + x, cv::v_setzero_u8());
        continue;
      }
      for (int i = 0; i < 16; ++i) o[x + i] = classify(p + 3 * i);
    }
#endif
    for (; x < bgr_roi.cols; ++x, p += 3) o[x] = classify(p);
  }
}

bool ColorModel::hue_in_range(double hue_deg) const {
  auto wrap = [](double h) {
    h = std::fmod(h, 360.0);
    return h < 0 ? h + 360.0 : h;
  };
  if (covers_all_hues(range_)) return true;
  const double h = wrap(hue_deg), lo = wrap(range_.hue_min_deg), hi = wrap(range_.hue_max_deg);
  return lo <= hi ? (h >= lo && h <= hi) : (h >= lo || h <= hi);
}

std::optional<ColorModel> ColorModel::learn_hue_histogram(const cv::Mat& bgr, const cv::Mat& mask,
                                                          int bins, const HsvRange& floor) {
  SG_EXPECTS(bgr.type() == CV_8UC3 && mask.type() == CV_8UC1 && mask.size() == bgr.size() &&
             bins > 1);
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::Mat sv_ok;
  cv::inRange(hsv, cv::Scalar(0, floor.saturation_min * 255.0, floor.value_min * 255.0),
              cv::Scalar(180, 256, 256), sv_ok);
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

std::optional<ColorModel> ColorModel::learn_hue_histogram_from_disc(const cv::Mat& bgr,
                                                                    const cv::Point2d& center_px,
                                                                    double radius_px, int bins,
                                                                    const HsvRange& floor,
                                                                    double shrink) {
  SG_EXPECTS(bgr.type() == CV_8UC3 && radius_px > 0 && shrink > 0);
  cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8UC1);
  // cv::circle takes fixed-point centres: 4 fractional bits keep the disc sub-pixel placed.
  constexpr int kShift = 4;
  cv::circle(mask,
             cv::Point(static_cast<int>(std::lround(center_px.x * 16)),
                       static_cast<int>(std::lround(center_px.y * 16))),
             static_cast<int>(std::lround(shrink * radius_px * 16)), cv::Scalar(255), cv::FILLED,
             cv::LINE_8, kShift);
  return learn_hue_histogram(bgr, mask, bins, floor);
}

cv::Mat ColorModel::likelihood(const cv::Mat& bgr, const cv::Rect& roi) const {
  SG_EXPECTS(bgr.type() == CV_8UC3);
  const cv::Rect r = roi & cv::Rect(0, 0, bgr.cols, bgr.rows);
  cv::Mat out;
  if (kind_ == ColorModelKind::hsv_range) {
    box_likelihood(bgr(r), out);
    return out;
  }
  cv::Mat hsv;
  cv::cvtColor(bgr(r), hsv, cv::COLOR_BGR2HSV);
  const double s_min = range_.saturation_min * 255.0, v_min = range_.value_min * 255.0;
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
