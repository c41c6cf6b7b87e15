#include "stereoguide/handeye/relative_disparity.hpp"

#include <cmath>

namespace stereoguide::handeye {

namespace {
struct Centred {
  double ul, vl, ur, vr;
};
Centred centred(const StereoPixel& p, const ImageCentres& c) {
  return {p.left_px.x() - c.left_px.x(), p.left_px.y() - c.left_px.y(),
          p.right_px.x() - c.right_px.x(), p.right_px.y() - c.right_px.y()};
}
}  // namespace

Outcome<double> magnification_ratio(const StereoPixel& target, const StereoPixel& reference,
                                    const std::vector<StereoPixel>& auxiliary,
                                    const ImageCentres& centres, const RsdOptions& options) {
  switch (options.ratio) {
    case RatioMode::unity:
      return {1.0, std::nullopt};
    case RatioMode::common_fit: {
      double num = 0, den = 0;
      auto add = [&](const StereoPixel& p) {
        const Centred c = centred(p, centres);
        if (std::abs(c.vr) < options.min_abs_v_px) return;
        num += c.vl * c.vr;
        den += c.vr * c.vr;
      };
      add(target);
      (void)reference;  // deliberately not used: it moves with the arm
      for (const StereoPixel& p : auxiliary) add(p);
      if (den <= 0) return {std::nullopt, RsdFailure::ratio_ill_conditioned};
      return {num / den, std::nullopt};
    }
    case RatioMode::per_point:
      break;
  }
  // per_point has no single ratio; report the target's.
  const Centred t = centred(target, centres);
  if (std::abs(t.vr) < options.min_abs_v_px)
    return {std::nullopt, RsdFailure::ratio_ill_conditioned};
  return {t.vl / t.vr, std::nullopt};
}

Outcome<double> relative_stereo_disparity(const StereoPixel& target, const StereoPixel& reference,
                                          const std::vector<StereoPixel>& auxiliary,
                                          const ImageCentres& centres, const RsdOptions& options) {
  const Centred t = centred(target, centres);
  const Centred f = centred(reference, centres);
  if (options.ratio == RatioMode::per_point) {
    // B Eq. 1 as written: rsd = (u_lt − u_lf) − ((v_lt/v_rt) u_rt − (v_lf/v_rf) u_rf).
    if (std::abs(t.vr) < options.min_abs_v_px || std::abs(f.vr) < options.min_abs_v_px)
      return {std::nullopt, RsdFailure::ratio_ill_conditioned};
    return {(t.ul - f.ul) - ((t.vl / t.vr) * t.ur - (f.vl / f.vr) * f.ur), std::nullopt};
  }
  const Outcome<double> s = magnification_ratio(target, reference, auxiliary, centres, options);
  if (!s) return {std::nullopt, s.failure};
  // Shared ratio: rsd = Δu_l − s Δu_r.
  return {(t.ul - f.ul) - *s.value * (t.ur - f.ur), std::nullopt};
}

Outcome<Eigen::Vector3d> pseudo_image_error(const StereoPixel& target, const StereoPixel& reference,
                                            const std::vector<StereoPixel>& auxiliary,
                                            const ImageCentres& centres,
                                            const RsdOptions& options) {
  const Outcome<double> rsd =
      relative_stereo_disparity(target, reference, auxiliary, centres, options);
  if (!rsd) return {std::nullopt, rsd.failure};
  const Eigen::Vector2d d = target.left_px - reference.left_px;
  return {Eigen::Vector3d(d.x(), d.y(), *rsd.value), std::nullopt};
}

const char* to_string(RatioMode mode) {
  switch (mode) {
    case RatioMode::per_point:
      return "per_point";
    case RatioMode::common_fit:
      return "common_fit";
    case RatioMode::unity:
      return "unity";
  }
  return "?";
}

std::optional<RatioMode> ratio_mode_from_string(const std::string& name) {
  if (name == "per_point") return RatioMode::per_point;
  if (name == "common_fit") return RatioMode::common_fit;
  if (name == "unity") return RatioMode::unity;
  return std::nullopt;
}

}  // namespace stereoguide::handeye
