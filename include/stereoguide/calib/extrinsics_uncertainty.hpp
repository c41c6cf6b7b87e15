#pragma once
// The 1σ of a stereo calibration's extrinsics (R, T) and baseline, from the corners it was
// estimated on: the Gauss–Newton covariance of the stereo step as calibrate_stereo runs it
// (intrinsics held fixed, as cv::stereoCalibrate with CALIB_FIX_INTRINSIC does):
//
//   parameters θ = (ω, T, pose_1 … pose_V): ω a small rotation applied to R (R = exp([ω]×)·R̂,
//   i.e. about the right camera's axes), T the translation, pose_i the board's pose in the left
//   camera (rotation vector, translation);
//   residuals r = reprojection errors of every corner in both cameras;
//   Σ_θ = s² (JᵀJ)⁻¹,  s² = ‖r‖² / (N − p)   (N residuals, p parameters)
//
// J by central differences. The σ therefore says how well the corners determine R and T given
// the intrinsics; the intrinsics' own uncertainty is not propagated into it.
#include <Eigen/Core>
#include <optional>

#include "stereoguide/calib/chessboard.hpp"
#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/result.hpp"

namespace stereoguide::calib {

struct ExtrinsicsUncertainty {
  Eigen::Vector3d sigma_rotation_deg;  // about the right camera's x, y, z axes
  Eigen::Vector3d sigma_T_m;           // of T's x, y, z
  double sigma_baseline_m = 0;         // of |T|: sqrt(uᵀ Σ_T u), u = T / |T|
  double residual_sigma_px = 0;        // s
};

// Board poses in the left camera come from solvePnP with the rig's left intrinsics. A failure
// (fewer residuals than parameters, a singular normal matrix) is a value (FailureKind::degenerate).
Result<ExtrinsicsUncertainty> stereo_extrinsics_uncertainty(const StereoRig& rig,
                                                            const StereoCornerSet& corners,
                                                            const BoardSpec& board);

}  // namespace stereoguide::calib
