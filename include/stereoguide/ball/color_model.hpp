#pragma once
// Colour model of the ball (METHODS A7, paper A §III.G: "colour segmentation of a red ball").
// Two interchangeable models, chosen by configuration:
//  - an HSV box: hue interval in degrees [0, 360) that may wrap through 0 (red: 340°..20°),
//    minimum saturation and value;
//  - a back-projected hue histogram (OpenCV calcBackProject), learnt from a sample of the ball,
//    with the same saturation/value floor (grey pixels have no meaningful hue).
// Both produce an 8-bit likelihood image (0..255) for cv::meanShift / cv::CamShift and a binary
// mask for contours.
//
// Sub-pixel edges need a signal that is *linear* in the fraction of a pixel covered by the ball
// (anti-aliasing, optical blur): hue and saturation are not. The model therefore also carries an
// opponent-colour direction w (BGR weights summing to zero): contrast = w · (B, G, R). For a ball
// of colour c_ball on a grey-ish background, w ∝ c_ball − mean(c_ball)·(1,1,1), which for red is ≈
// R − (G + B)/2. A mixed pixel α·ball + (1 − α)·background maps to α·w·ball + (1 − α)·w·bg, so the
// half-level crossing of a radial profile is the silhouette edge (see blob_tracker.hpp).
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>

namespace stereoguide::ball {

struct HsvRange {
  double hue_min_deg = 340.0;  // wraps through 0 when hue_min_deg > hue_max_deg
  double hue_max_deg = 20.0;
  double saturation_min = 0.45;  // [0, 1]
  double value_min = 0.12;       // [0, 1]
};

enum class ColorModelKind { hsv_range, hue_histogram };

class ColorModel {
 public:
  // Red ball defaults: the HSV box above, contrast w = R − (G + B)/2.
  ColorModel() : ColorModel(HsvRange{}) {}
  // Without `contrast_bgr`, w is that of the saturated colour at the middle of the hue interval
  // (red: R − (G + B)/2; blue: B − (G + R)/2), so a ball of any hue has silhouette edges. A hue
  // interval of 360° or more (0..360) admits every hue. Throws Error on non-finite bounds or a
  // saturation/value floor outside [0, 1].
  explicit ColorModel(const HsvRange& range,
                      const std::optional<std::array<double, 3>>& contrast_bgr = std::nullopt);

  // Hue histogram (`bins` over 0..360°) of the pixels of `bgr` under `mask` (CV_8U, non-zero =
  // ball) that pass the saturation/value floor of `floor`; the contrast direction is taken from
  // the mean colour of those pixels. Returns nullopt if fewer than 20 pixels qualify.
  static std::optional<ColorModel> learn_hue_histogram(const cv::Mat& bgr, const cv::Mat& mask,
                                                       int bins = 30, const HsvRange& floor = {});

  // The same from the disc of radius shrink · radius_px around center_px (full-image pixels): a
  // detected ball's silhouette teaches the histogram (the shrink keeps mixed edge pixels out).
  static std::optional<ColorModel> learn_hue_histogram_from_disc(const cv::Mat& bgr,
                                                                 const cv::Point2d& center_px,
                                                                 double radius_px, int bins = 30,
                                                                 const HsvRange& floor = {},
                                                                 double shrink = 0.8);

  ColorModelKind kind() const { return kind_; }
  const HsvRange& range() const { return range_; }

  // Likelihood 0..255 (CV_8U) of `bgr(roi)` being ball: 255 inside the HSV box (hsv_range) or
  // the normalised histogram bin (hue_histogram); 0 below the saturation/value floor.
  // The HSV box is tested in one pass straight from BGR, bit-identical to cv::cvtColor(BGR2HSV)
  // followed by cv::inRange on the box (tests/ball/color_model_test.cpp checks all 2²⁴ colours):
  // no HSV image, and the hue is computed only for pixels that pass the saturation/value floor.
  cv::Mat likelihood(const cv::Mat& bgr, const cv::Rect& roi) const;
  // Binary mask (0/255) of likelihood ≥ threshold (for the HSV box: inside the box).
  cv::Mat mask(const cv::Mat& bgr, const cv::Rect& roi) const;
  // The mask that mask() would return, from an already computed likelihood.
  cv::Mat mask_from_likelihood(const cv::Mat& likelihood) const;

  // Linear opponent-colour contrast w · (B, G, R) of one pixel (see the header comment).
  double contrast(const cv::Vec3b& bgr) const {
    return w_[0] * bgr[0] + w_[1] * bgr[1] + w_[2] * bgr[2];
  }
  const std::array<double, 3>& contrast_weights_bgr() const { return w_; }

  // Whether a hue (degrees) lies inside the HSV box, honouring wrap-around.
  bool hue_in_range(double hue_deg) const;

 private:
  ColorModelKind kind_ = ColorModelKind::hsv_range;
  HsvRange range_;
  std::array<double, 3> w_{-0.5, -0.5, 1.0};
  cv::Mat hue_hist_;  // CV_32F, bins × 1, max-normalised to 255 (hue_histogram only)
  double mask_threshold_ = 128;
  // HSV box in OpenCV's 8-bit units (H = degrees / 2, S and V 0..255), bounds rounded as
  // cv::inRange rounds them; min_chroma_[v] = smallest max − min of a pixel with value v that
  // reaches saturation_min and value_min (256: none), so the floor costs one lookup per pixel.
  int hue_lo_ = 0, hue_hi_ = 0;
  std::array<std::uint16_t, 256> min_chroma_{};
  std::uint16_t prefilter_value_ = 0, prefilter_saturation_ = 0;  // v_lo, max(s_lo − 1, 0)
  void box_likelihood(const cv::Mat& bgr_roi, cv::Mat& out) const;
};

}  // namespace stereoguide::ball
