#pragma once
// The paper's extended-Kalman-filter camera calibration (METHODS A1, paper A §III.A, Fig. 2),
// extended from one pose to many views.
//
// State (one block per view, shared intrinsics), 7·views + 7 entries:
//   x = (q0 q1 q2 q3 x0 y0 z0)_view1 … (…)_viewV, fu fv u0 v0 k1 k2 k5
// with (q, t) = T_camera_board of that view: p_cam = R(q) p_board + t, R(q) the paper's quadratic
// quaternion matrix (exactly a rotation only for |q| = 1), and the paper's k5 = OpenCV's k3.
// Tangential terms (paper k3, k4 = OpenCV p1, p2) are not in the paper's state: they stay 0.
// For V = 1 this is exactly the paper's 14-state filter.
//
// Static model x_{k+1} = x_k (A = I, process noise Q); one observation per calibration point,
//   z_k = (u_k, v_k, 0),   h(x) = (u(x; X_k), v(x; X_k), q0²+q1²+q2²+q3² − 1)
// the third row being the unit-quaternion pseudo-observation of that point's view. Per point:
//   P⁻ = P + Q,  K = P⁻Hᵀ(HP⁻Hᵀ + R)⁻¹,  x̂ = x̂⁻ + K(z − h(x̂⁻)),  P = P⁻ − K S Kᵀ.
// The filter loops over all points for n passes (paper Fig. 2).
//
// (interpretation) The paper does not say what happens to P between passes. Three choices:
//  - PassCovariance::reinflate (default): pass 1 starts from the broad prior P0; pass k > 1 starts
//    from the previous pass's P multiplied by `reinflation` (10: a prior ~3 σ wide around the
//    current estimate). Each pass is a fresh look at all points near the current linearisation,
//    so the fixed point is the least-squares optimum; the reported covariance has the last pass's
//    prior information removed, P_data = (P⁻¹ − P_prior⁻¹)⁻¹, so every point counts once.
//  - PassCovariance::reset: every pass restarts from P0. The first points of each pass then make
//    large jumps far from the linearisation point, and the estimate drifts from pass to pass.
//  - PassCovariance::carry: P carries on, so each point is counted n times: σ too small by √n.
// Measured side by side in docs/results/calib.md.
// H uses BrownCamera::project's analytic Jacobians (d_q_d_p, d_q_d_params).
// Standard deviations: diag(P_data)^½ with R = σ̂² I, σ̂² = Σ r² / (2N − n_params) from the final
// residuals (as OpenCV's calibrateCamera computes its stdDeviationsIntrinsics).
// Extension (off by default, `estimate_tangential`): the state also holds p1, p2 (paper k3, k4),
// 7·views + 9 entries, the same parameters as cv::calibrateCamera's default.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "stereoguide/camera/brown_camera.hpp"

namespace stereoguide::calib {

enum class PassCovariance { reinflate, reset, carry };

struct EkfOptions {
  // n of paper Fig. 2: an upper bound, the filter stops when the RMS settles (9–10 passes per
  // filter on OpenCV's sample set; a strongly distorted start needs 20–30, and stopping at 12 left
  // cx 2.8 px off on rendered boards). `converged` in the results says whether it settled.
  int passes = 100;
  double pixel_sigma_px = 0.5;     // R for the first pass; later passes use the measured σ̂
  double quaternion_sigma = 1e-4;  // R of the |q|² − 1 pseudo-observation
  double process_noise = 0.0;      // Q = process_noise² I per point (static model)
  PassCovariance pass_covariance = PassCovariance::reinflate;
  double reinflation = 10.0;  // P_prior of pass k > 1 = reinflation × P of pass k − 1 (3 σ wide)
  bool estimate_tangential = false;  // extension: p1, p2 in the state too
  double convergence_px = 1e-6;      // stop when the RMS changes less than this between passes
};

// Derivative of R(q) p, 3×4, for the paper's quaternion matrix (METHODS A1) as
// geometry/rigid_transform.hpp's rotation_from_quaternion(q0, q1, q2, q3) builds it.
Eigen::Matrix<double, 3, 4> d_Rp_d_q(const Eigen::Vector4d& q_wxyz, const Eigen::Vector3d& p);

// Pixel of p_board in a view with pose (q, t) and the camera: q_px = project(R(q) p + t).
// d_q_d_pose 2×7 (q0..q3, t); d_q_d_intr 2×9 (fx fy cx cy k1 k2 p1 p2 k3, OpenCV order; the
// paper's state uses columns 0–5 and 8).
Eigen::Vector2d project_board_point(const BrownCamera& camera, const Eigen::Vector4d& q_wxyz,
                                    const Eigen::Vector3d& t, const Eigen::Vector3d& p_board,
                                    Eigen::Matrix<double, 2, 7>* d_q_d_pose = nullptr,
                                    Eigen::Matrix<double, 2, 9>* d_q_d_intr = nullptr);

// Points of one calibration view: board (object) frame and measured pixels, same order.
struct CalibrationView {
  std::vector<Eigen::Vector3d> p_board;
  std::vector<Eigen::Vector2d> q_px;
};
std::vector<CalibrationView> make_views(const std::vector<std::vector<cv::Point3f>>& p_board,
                                        const std::vector<std::vector<cv::Point2f>>& q_px);

struct InitialEstimate {
  BrownCamera camera;  // no distortion
  std::vector<Eigen::Isometry3d> T_camera_board;
};
// Planar targets (z = 0 in the board frame): Zhang's closed form from the view homographies
// (cv::initCameraMatrix2D), then each view's pose by cv::solvePnP (iterative) with that K.
InitialEstimate initial_estimate_zhang(const std::vector<CalibrationView>& views,
                                       cv::Size image_size);
// One view of ≥ 6 non-coplanar known 3-D points (the paper's regime): DLT for the 3×4 projection
// matrix, RQ decomposition into K (skew dropped) and the pose. nullopt if degenerate.
std::optional<InitialEstimate> initial_estimate_dlt(const CalibrationView& view,
                                                    cv::Size image_size);

struct EkfCalibration {
  BrownCamera camera;                             // p1 = p2 = 0, model k5
  std::vector<Eigen::Isometry3d> T_camera_board;  // per view, q normalised on output
  // σ of fx fy cx cy k1 k2 p1 p2 k3 (OpenCV order); nullopt for p1, p2 unless estimated.
  std::array<std::optional<double>, 9> sigma_intrinsics;
  Eigen::MatrixXd covariance;  // final P_data (7·views + 7 or + 9)
  double rms_px = 0;           // sqrt(mean ‖q − q̂‖²), as calibrateCamera
  std::vector<double> per_view_rms_px;
  std::vector<Eigen::Vector2d> mean_signed_error_px_per_view;
  Eigen::Vector2d mean_signed_error_px = Eigen::Vector2d::Zero();  // the paper's x / y numbers
  double residual_sigma_px = 0;                                    // σ̂
  int passes_run = 0;
  bool converged = false;                // the RMS settled before options.passes ran out
  double max_quaternion_norm_error = 0;  // max | |q|² − 1 | before normalisation
};

EkfCalibration calibrate_camera_ekf(const std::vector<CalibrationView>& views,
                                    const InitialEstimate& init, const EkfOptions& options = {});

// Stereo extrinsics with both cameras' intrinsics fixed (as stereoCalibrate CALIB_FIX_INTRINSIC):
// state = left poses (7 per view) + (q, t) of T_right_left; each point observes
// (u_l, v_l, u_r, v_r, |q_view|²−1, |q_rl|²−1) with p_right = R(q_rl)(R(q_view) p + t_view) + t_rl.
struct EkfStereoExtrinsics {
  Eigen::Isometry3d T_right_left = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> T_left_board;
  Eigen::Matrix<double, 6, 1> sigma_rotation_translation;  // σ of (rotation vector rad, t m)
  double rms_px = 0;  // sqrt(Σ over both cameras ‖e‖² / (2N)), as stereoCalibrate
  std::vector<double> per_view_rms_left_px, per_view_rms_right_px;
  int passes_run = 0;
  bool converged = false;
};
EkfStereoExtrinsics estimate_stereo_extrinsics_ekf(
    const BrownCamera& left, const BrownCamera& right,
    const std::vector<CalibrationView>& views_left, const std::vector<CalibrationView>& views_right,
    const std::vector<Eigen::Isometry3d>& T_left_board_init,
    const std::vector<Eigen::Isometry3d>& T_right_board_init, const EkfOptions& options = {});

}  // namespace stereoguide::calib
