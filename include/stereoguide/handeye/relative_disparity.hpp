#pragma once
// Relative stereo disparity and the pseudo-3D image error (METHODS B1–B2, paper B Eq. 1 and 3).
//
//   rsd = (u_lt − u_lf) − ( (v_lt / v_rt) u_rt − (v_lf / v_rf) u_rf )          (B Eq. 1)
//   e   = (u_lt − u_lf,  v_lt − v_lf,  rsd)ᵀ ≈ M w,   w = p_target − p_reference (B Eq. 3)
//
// u, v are measured from each camera's principal point; uncalibrated, the image centre stands in
// for it (robot::SensorSpec::centre_*). v_l / v_r is the relative magnification of the two images
// for that point (both ≈ f/Z); it is ill-conditioned when |v_r| is small (a point on or near the
// principal point's row, e.g. a fixated target). The ratio can therefore be taken
//   per_point  — as Eq. 1 literally, one ratio per point (refused when |v_r| < min_abs_v_px);
//   common_fit — one ratio for both points, least squares over the target and the auxiliary
//                points with |v_r| ≥ min_abs_v_px:  s = Σ v_l v_r / Σ v_r². The reference point is
//                left out on purpose, and callers should pass only static auxiliary points (the
//                target plate's corners): a ratio that moves with the arm makes e(w) non-linear
//                (measured: 0.28 mm depth std from that alone at 45 mm, docs/handeye.md);
//   unity      — s = 1 (equal magnification assumed; M absorbs the rest linearly).
// For any non-zero ratio shared by the two points, e = 0 ⇔ the points coincide (both images
// agree), so the ratio only sets the gain and noise of the third component; docs/handeye.md
// reports the measured noise of each choice.
// Pixels: docs/conventions.md.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace stereoguide::handeye {

// One point seen in both images (full-image pixels).
struct StereoPixel {
  Eigen::Vector2d left_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d right_px = Eigen::Vector2d::Zero();
};

// The principal-point stand-ins of the two cameras (pixels).
struct ImageCentres {
  Eigen::Vector2d left_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d right_px = Eigen::Vector2d::Zero();
};

enum class RatioMode { per_point, common_fit, unity };

struct RsdOptions {
  RatioMode ratio =
      RatioMode::unity;        // measured as accurate as common_fit and never ill-conditioned
  double min_abs_v_px = 20.0;  // |v_r| below this is not used for a ratio
};

enum class RsdFailure {
  ratio_ill_conditioned,  // a point (per_point) or all points (common_fit) have |v_r| <
                          // min_abs_v_px
};

// Either the value or the reason it could not be formed.
template <class T>
struct Outcome {
  std::optional<T> value;
  std::optional<RsdFailure> failure;
  explicit operator bool() const { return value.has_value(); }
};

// The magnification ratio s = v_l / v_r used for both points under `options` (auxiliary points
// only matter for common_fit).
Outcome<double> magnification_ratio(const StereoPixel& target, const StereoPixel& reference,
                                    const std::vector<StereoPixel>& auxiliary,
                                    const ImageCentres& centres, const RsdOptions& options);

// B Eq. 1 (per_point) or its shared-ratio form rsd = Δu_l − s Δu_r.
Outcome<double> relative_stereo_disparity(const StereoPixel& target, const StereoPixel& reference,
                                          const std::vector<StereoPixel>& auxiliary,
                                          const ImageCentres& centres,
                                          const RsdOptions& options = {});

// e = (u_lt − u_lf, v_lt − v_lf, rsd) in pixels (B Eq. 3).
Outcome<Eigen::Vector3d> pseudo_image_error(const StereoPixel& target, const StereoPixel& reference,
                                            const std::vector<StereoPixel>& auxiliary,
                                            const ImageCentres& centres,
                                            const RsdOptions& options = {});

const char* to_string(RatioMode mode);
std::optional<RatioMode> ratio_mode_from_string(const std::string& name);

}  // namespace stereoguide::handeye
