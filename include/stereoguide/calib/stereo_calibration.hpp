#pragma once
// Stereo calibration from detected chessboard corners (issue 3): OpenCV's recipe or the paper's
// EKF (METHODS A1), with the same result type so the CLI and the comparison treat them alike.
// Frames: docs/conventions.md; the rig's T_right_left is OpenCV's (R, T): X_right = R X_left + T.
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/calib/chessboard.hpp"
#include "stereoguide/calib/ekf_calibration.hpp"
#include "stereoguide/calib/extrinsics_uncertainty.hpp"
#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::calib {

enum class CalibrationMethod { opencv, ekf };
// "opencv" | "ekf"; throws Error naming `where` otherwise.
CalibrationMethod parse_calibration_method(const std::string& text,
                                           const std::string& where = "--method");

// One intrinsic parameter with its standard deviation; sigma is nullopt for a parameter the
// method holds fixed (the EKF's p1, p2), never 0 as a stand-in.
struct ParameterEstimate {
  std::string name;  // fx fy cx cy k1 k2 p1 p2 k3 (OpenCV order)
  double value = 0;
  std::optional<double> sigma;
};

struct CameraCalibration {
  BrownCamera camera;
  std::vector<ParameterEstimate> parameters;
  double rms_px = 0;                    // sqrt(mean ‖e‖²), calibrateCamera's definition
  std::vector<double> per_view_rms_px;  // from the single-camera calibration
};

struct ViewReport {
  std::string left_name, right_name;
  double rms_left_px = 0, rms_right_px = 0;  // in the stereo solution
  double rms_px = 0;                         // both cameras: sqrt((l² + r²) / 2)
  bool outlier = false;
};

struct StereoCalibration {
  CalibrationMethod method = CalibrationMethod::opencv;
  StereoRig rig;
  CameraCalibration left, right;
  double rms_stereo_px = 0;  // stereoCalibrate's definition: sqrt(Σ both cameras ‖e‖² / (2N))
  std::vector<ViewReport> views;
  std::vector<SkippedPair> skipped;
  // 1σ of R (angles), T and the baseline (extrinsics_uncertainty.hpp, intrinsics held fixed);
  // nullopt when the corners do not determine them, with the reason in extrinsics_sigma_failure.
  std::optional<ExtrinsicsUncertainty> extrinsics_sigma;
  std::string extrinsics_sigma_failure;
  int ekf_passes = 0;         // EKF only
  bool ekf_converged = true;  // EKF only: every filter settled within EkfOptions::passes
};

// `--method opencv`: cv::calibrateCamera per camera (5 coefficients, default flags and criteria;
// the extended overload for stdDeviationsIntrinsics and perViewErrors), then cv::stereoCalibrate
// with CALIB_FIX_INTRINSIC — the baseline users know, on exactly these corners.
// `--method ekf`: Zhang initial estimate (cv::initCameraMatrix2D + solvePnP), the many-view EKF
// per camera, then the EKF for the stereo extrinsics (see ekf_calibration.hpp).
StereoCalibration calibrate_stereo(const StereoCornerSet& corners, const BoardSpec& board,
                                   CalibrationMethod method, const EkfOptions& ekf_options = {});

// Whether the pairs fit one rig at all: nullopt when they do; else the reason, naming the worst
// pairs. The stereo step holds the intrinsics fixed, so its RMS is normally close to the cameras'
// own (0.447 px vs 0.408 / 0.458 on OpenCV's sample set); mismatched pairs (two right images
// swapped gave 40 px and a 0.34 m "baseline" for 0.084 m) or a camera that moved between shots
// give an RMS many times larger. Refused when rms_stereo > max(1 px, 3 × the cameras' RMS) and
// the worst pair's RMS is over 3 × the median pair's (one pair stands out), or when rms_stereo >
// max(5 px, 10 × the cameras' RMS) (every pair far off).
std::optional<std::string> stereo_inconsistency(const StereoCalibration& cal);

// Views "far above the rest": rms > max(2 × median, median + 4 × 1.4826 × MAD) over all views.
// (interpretation: a robust z-score of 4, with a floor of twice the median so a uniformly good set
// with a tiny spread does not flag views a few hundredths of a pixel worse.)
std::vector<bool> flag_outlier_views(const std::vector<double>& rms_px);

}  // namespace stereoguide::calib
