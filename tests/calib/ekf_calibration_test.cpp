// The paper's EKF (METHODS A1): Jacobians against numerical derivatives, accuracy against known
// truth (strong distortion), against OpenCV on its own sample set, and the paper's regime.
#include "stereoguide/calib/ekf_calibration.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>

#include "calib/sample_corners.hpp"
#include "calib/synthetic_views.hpp"
#include "stereoguide/calib/stereo_calibration.hpp"
#include "stereoguide/geometry/rigid_transform.hpp"

namespace stereoguide::calib {
namespace {

using stereoguide::testing::sample_board;
using stereoguide::testing::sample_corners;

TEST(QuaternionRotation, MatchesEigenForUnitQuaternion) {
  const Eigen::Quaterniond qe(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()));
  const Eigen::Vector4d q(qe.w(), qe.x(), qe.y(), qe.z());
  EXPECT_TRUE(
      rotation_from_quaternion(q[0], q[1], q[2], q[3]).isApprox(qe.toRotationMatrix(), 1e-12));
}

TEST(QuaternionRotation, JacobianMatchesNumerical) {
  const Eigen::Vector4d q(0.9, 0.2, -0.3,
                          0.25);  // deliberately not unit: the paper's R(q) is used as is
  const Eigen::Vector3d p(0.1, -0.2, 0.05);
  const Eigen::Matrix<double, 3, 4> J = d_Rp_d_q(q, p);
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d qp = q, qm = q;
    qp[k] += 1e-6;
    qm[k] -= 1e-6;
    const Eigen::Vector3d num = (rotation_from_quaternion(qp[0], qp[1], qp[2], qp[3]) * p -
                                 rotation_from_quaternion(qm[0], qm[1], qm[2], qm[3]) * p) /
                                2e-6;
    EXPECT_LT((num - J.col(k)).norm(), 1e-8) << k;
  }
}

TEST(ProjectBoardPoint, JacobiansMatchNumerical) {
  BrownCamera cam = stereoguide::testing::strong_distortion_rig().left;
  cam.dist[2] = 0.002;
  cam.dist[3] = -0.001;
  const Eigen::Vector4d q = Eigen::Vector4d(0.98, 0.1, -0.15, 0.05).normalized();
  const Eigen::Vector3d t(-0.05, 0.03, 0.6), p(0.1, 0.07, 0);
  Eigen::Matrix<double, 2, 7> d_pose;
  Eigen::Matrix<double, 2, 9> d_intr;
  project_board_point(cam, q, t, p, &d_pose, &d_intr);
  for (int k = 0; k < 7; ++k) {
    Eigen::Vector4d qp = q, qm = q;
    Eigen::Vector3d tp = t, tm = t;
    const double h = 1e-7;
    if (k < 4) {
      qp[k] += h;
      qm[k] -= h;
    } else {
      tp[k - 4] += h;
      tm[k - 4] -= h;
    }
    const Eigen::Vector2d num =
        (project_board_point(cam, qp, tp, p) - project_board_point(cam, qm, tm, p)) / (2 * h);
    EXPECT_LT((num - d_pose.col(k)).norm(), 1e-4 * (1 + num.norm())) << "pose " << k;
  }
  for (int k = 0; k < 9; ++k) {
    BrownCamera cp = cam, cm = cam;
    const double h = k < 4 ? 1e-4 : 1e-7;
    double* vp[9] = {&cp.fx,      &cp.fy,      &cp.cx,      &cp.cy,     &cp.dist[0],
                     &cp.dist[1], &cp.dist[2], &cp.dist[3], &cp.dist[4]};
    double* vm[9] = {&cm.fx,      &cm.fy,      &cm.cx,      &cm.cy,     &cm.dist[0],
                     &cm.dist[1], &cm.dist[2], &cm.dist[3], &cm.dist[4]};
    *vp[k] += h;
    *vm[k] -= h;
    const Eigen::Vector2d num =
        (project_board_point(cp, q, t, p) - project_board_point(cm, q, t, p)) / (2 * h);
    EXPECT_LT((num - d_intr.col(k)).norm(), 1e-5 * (1 + num.norm())) << "intrinsic " << k;
  }
}

TEST(Dlt, RecoversExactCameraFromNoiseFreePoints) {
  BrownCamera cam = stereoguide::testing::strong_distortion_rig().left.without_distortion();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  CalibrationView view;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.02, -0.01, 0.9);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p(0.2 * u(rng), 0.15 * u(rng), 0.15 * u(rng));
    view.p_board.push_back(p);
    view.q_px.push_back(cam.project(T * p));
  }
  const auto init = initial_estimate_dlt(view, cv::Size(640, 480));
  ASSERT_TRUE(init);
  EXPECT_NEAR(init->camera.fx, cam.fx, 1e-6 * cam.fx);
  EXPECT_NEAR(init->camera.fy, cam.fy, 1e-6 * cam.fy);
  EXPECT_NEAR(init->camera.cx, cam.cx, 1e-5);
  EXPECT_NEAR(init->camera.cy, cam.cy, 1e-5);
  EXPECT_TRUE(init->T_camera_board[0].isApprox(T, 1e-8));
  // Coplanar points: no unique P.
  for (auto& p : view.p_board) p.z() = 0;
  EXPECT_FALSE(initial_estimate_dlt(view, cv::Size(640, 480)).has_value());
}

// Synthetic truth with strong distortion (exact projections + 0.1 px noise), issue 3 tolerances.
TEST(EkfSynthetic, StrongDistortionMeetsIssueTolerances) {
  const StereoRig truth = stereoguide::testing::strong_distortion_rig();
  const BoardSpec board{9, 6, 0.03};
  const auto corners = stereoguide::testing::synthetic_corners(truth, board, 20, 0.1, 7);
  for (const auto method : {CalibrationMethod::ekf, CalibrationMethod::opencv}) {
    const auto cal = calibrate_stereo(corners, board, method);
    const char* name = method == CalibrationMethod::ekf ? "ekf" : "opencv";
    for (int c = 0; c < 2; ++c) {
      const BrownCamera& est = c == 0 ? cal.rig.left : cal.rig.right;
      const BrownCamera& tru = c == 0 ? truth.left : truth.right;
      EXPECT_NEAR(est.fx, tru.fx, 0.003 * tru.fx) << name << c;
      EXPECT_NEAR(est.fy, tru.fy, 0.003 * tru.fy) << name << c;
      EXPECT_NEAR(est.cx, tru.cx, 1.0) << name << c;
      EXPECT_NEAR(est.cy, tru.cy, 1.0) << name << c;
      EXPECT_NEAR(est.dist[0], tru.dist[0], 0.01) << name << c;
    }
    EXPECT_NEAR(cal.rig.baseline_m(), truth.baseline_m(), 0.005 * truth.baseline_m()) << name;
    EXPECT_NEAR(cal.rms_stereo_px, 0.1 * std::sqrt(2.0), 0.03)
        << name;  // ‖e‖ RMS of 0.1 px per axis
    std::printf(
        "synthetic %s: fx %.3f (%.3f) cx %.3f (%.3f) k1 %.5f (%.5f) baseline %.6f (%.6f) rms "
        "%.4f\n",
        name, cal.rig.left.fx, truth.left.fx, cal.rig.left.cx, truth.left.cx, cal.rig.left.dist[0],
        truth.left.dist[0], cal.rig.baseline_m(), truth.baseline_m(), cal.rms_stereo_px);
  }
}

// OpenCV's sample set, same corners: the EKF's RMS within 2 % of OpenCV's and its intrinsics
// within 3 σ of OpenCV's (σ of both combined; same model: the paper's state has no p1, p2, so
// it is compared with calibrateCamera CALIB_ZERO_TANGENT_DIST; with the tangential extension it
// is compared with calibrateCamera's default).
TEST(EkfRealData, MatchesOpenCvOnSampleSet) {
  const auto& set = sample_corners();
  std::vector<std::vector<cv::Point3f>> obj(set.pairs.size(), sample_board().object_points());
  for (const bool tangential : {false, true}) {
    for (int c = 0; c < 2; ++c) {
      std::vector<std::vector<cv::Point2f>> q;
      for (const auto& p : set.pairs) q.push_back(c == 0 ? p.q_left : p.q_right);
      cv::Mat K, D, sd_i, sd_e, pv;
      std::vector<cv::Mat> rv, tv;
      const double rms_cv = cv::calibrateCamera(obj, q, set.image_size, K, D, rv, tv, sd_i, sd_e,
                                                pv, tangential ? 0 : cv::CALIB_ZERO_TANGENT_DIST);
      EkfOptions o;
      o.estimate_tangential = tangential;
      const auto views = make_views(obj, q);
      const auto ekf =
          calibrate_camera_ekf(views, initial_estimate_zhang(views, set.image_size), o);
      EXPECT_LT(ekf.rms_px, 1.02 * rms_cv) << "camera " << c << " tangential " << tangential;
      const double est[9] = {ekf.camera.fx,      ekf.camera.fy,      ekf.camera.cx,
                             ekf.camera.cy,      ekf.camera.dist[0], ekf.camera.dist[1],
                             ekf.camera.dist[2], ekf.camera.dist[3], ekf.camera.dist[4]};
      const double ref[9] = {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2),
                             K.at<double>(1, 2), D.at<double>(0),    D.at<double>(1),
                             D.at<double>(2),    D.at<double>(3),    D.at<double>(4)};
      for (int k = 0; k < 9; ++k) {
        if (!ekf.sigma_intrinsics[static_cast<size_t>(k)]) continue;
        const double s = *ekf.sigma_intrinsics[static_cast<size_t>(k)];
        EXPECT_GT(s, 0.5 * sd_i.at<double>(k)) << k;  // σ from P agree with OpenCV's to a factor 2
        EXPECT_LT(s, 2.0 * sd_i.at<double>(k)) << k;
        EXPECT_LT(std::abs(est[k] - ref[k]), 3 * s)
            << "param " << k << " camera " << c << " tangential " << tangential;
      }
      std::printf("real cam %d tangential %d: rms ekf %.6f opencv %.6f ratio %.4f passes %d\n", c,
                  tangential, ekf.rms_px, rms_cv, ekf.rms_px / rms_cv, ekf.passes_run);
    }
  }
}

TEST(EkfRealData, PassCovarianceInterpretations) {
  const auto& set = sample_corners();
  std::vector<std::vector<cv::Point3f>> obj(set.pairs.size(), sample_board().object_points());
  std::vector<std::vector<cv::Point2f>> q;
  for (const auto& p : set.pairs) q.push_back(p.q_left);
  const auto views = make_views(obj, q);
  const auto init = initial_estimate_zhang(views, set.image_size);
  double rms[3], sigma_fx[3];
  const PassCovariance modes[3] = {PassCovariance::reinflate, PassCovariance::reset,
                                   PassCovariance::carry};
  for (int m = 0; m < 3; ++m) {
    EkfOptions o;
    o.pass_covariance = modes[m];
    o.passes = 8;
    o.convergence_px = 0;  // run all 8 passes
    const auto e = calibrate_camera_ekf(views, init, o);
    rms[m] = e.rms_px;
    sigma_fx[m] = *e.sigma_intrinsics[0];
    std::printf("pass covariance %d: rms %.6f sigma_fx %.4f fx %.3f cx %.3f\n", m, e.rms_px,
                sigma_fx[m], e.camera.fx, e.camera.cx);
  }
  EXPECT_LT(rms[0], rms[1]);                  // reset drifts
  EXPECT_LT(rms[0], rms[2]);                  // carry converges slowly
  EXPECT_LT(sigma_fx[2], 0.7 * sigma_fx[0]);  // carry counts every point n times
}

// The paper's regime: one view of 10 groups × 5 known non-coplanar 3-D points, 0.1 px noise; the
// 14-state EKF (DLT initial estimate) against Levenberg–Marquardt (cv::calibrateCamera with the
// same initial guess, CALIB_USE_INTRINSIC_GUESS | CALIB_ZERO_TANGENT_DIST: the same parameters).
TEST(EkfPaperRegime, TenGroupsOfFivePoints) {
  BrownCamera cam;
  cam.fx = 800;
  cam.fy = 800;
  cam.cx = 320;
  cam.cy = 240;
  cam.dist = {-0.2, 0.08, 0, 0, 0, 0, 0, 0};
  cam.width = 640;
  cam.height = 480;
  const int trials = 40;
  double sum_ekf[2] = {0, 0}, sum_lm[2] = {0, 0}, rms_ekf = 0, rms_lm = 0;
  Eigen::Matrix<double, 7, 1> abs_err_ekf = Eigen::Matrix<double, 7, 1>::Zero(),
                              abs_err_lm = abs_err_ekf;
  const double truth[7] = {cam.fx, cam.fy, cam.cx, cam.cy, cam.dist[0], cam.dist[1], cam.dist[4]};
  for (int trial = 0; trial < trials; ++trial) {
    std::mt19937_64 rng(1000 + trial);
    std::uniform_real_distribution<double> u(-1, 1);
    std::normal_distribution<double> n(0, 0.1);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(0, 0, 1.0);
    CalibrationView view;
    for (int g = 0; g < 10; ++g) {
      const Eigen::Vector3d centre(0.25 * u(rng), 0.18 * u(rng), 0.2 * u(rng));
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector3d p = centre + 0.04 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        view.p_board.push_back(p);
        view.q_px.push_back(cam.project(T * p) + Eigen::Vector2d(n(rng), n(rng)));
      }
    }
    const auto init = initial_estimate_dlt(view, cv::Size(640, 480));
    ASSERT_TRUE(init);
    const auto ekf = calibrate_camera_ekf({view}, *init);
    // LM with the same initial estimate.
    std::vector<std::vector<cv::Point3f>> obj(1);
    std::vector<std::vector<cv::Point2f>> img(1);
    for (size_t i = 0; i < view.p_board.size(); ++i) {
      obj[0].emplace_back(view.p_board[i].x(), view.p_board[i].y(), view.p_board[i].z());
      img[0].emplace_back(view.q_px[i].x(), view.q_px[i].y());
    }
    cv::Mat K = init->camera.camera_matrix(), D = cv::Mat::zeros(1, 5, CV_64F);
    std::vector<cv::Mat> rv, tv;
    const double lm_rms =
        cv::calibrateCamera(obj, img, cv::Size(640, 480), K, D, rv, tv,
                            cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_ZERO_TANGENT_DIST);
    std::vector<cv::Point2f> reproj;
    cv::projectPoints(obj[0], rv[0], tv[0], K, D, reproj);
    for (size_t i = 0; i < reproj.size(); ++i) {
      sum_lm[0] += img[0][i].x - reproj[i].x;
      sum_lm[1] += img[0][i].y - reproj[i].y;
    }
    sum_ekf[0] += ekf.mean_signed_error_px.x() * 50;
    sum_ekf[1] += ekf.mean_signed_error_px.y() * 50;
    rms_ekf += ekf.rms_px;
    rms_lm += lm_rms;
    const double e[7] = {ekf.camera.fx,      ekf.camera.fy,      ekf.camera.cx,     ekf.camera.cy,
                         ekf.camera.dist[0], ekf.camera.dist[1], ekf.camera.dist[4]};
    const double l[7] = {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2),
                         K.at<double>(1, 2), D.at<double>(0),    D.at<double>(1),
                         D.at<double>(4)};
    for (int k = 0; k < 7; ++k) {
      abs_err_ekf[k] += std::abs(e[k] - truth[k]) / trials;
      abs_err_lm[k] += std::abs(l[k] - truth[k]) / trials;
    }
  }
  rms_ekf /= trials;
  rms_lm /= trials;
  const double n_pts = 50.0 * trials;
  std::printf(
      "paper regime (%d trials): mean signed error EKF x %.5f y %.5f px, LM x %.5f y %.5f px; rms "
      "EKF %.4f LM %.4f\n",
      trials, sum_ekf[0] / n_pts, sum_ekf[1] / n_pts, sum_lm[0] / n_pts, sum_lm[1] / n_pts, rms_ekf,
      rms_lm);
  const char* names[7] = {"fu", "fv", "u0", "v0", "k1", "k2", "k5"};
  for (int k = 0; k < 7; ++k)
    std::printf("  mean |error| %s: EKF %.5g  LM %.5g\n", names[k], abs_err_ekf[k], abs_err_lm[k]);
  // The EKF reaches the same least-squares fit as LM (RMS within 2 %), unbiased (mean signed
  // error far below the noise), with parameter errors of the same size.
  EXPECT_LT(rms_ekf, 1.02 * rms_lm);
  EXPECT_LT(std::abs(sum_ekf[0] / n_pts), 0.01);
  EXPECT_LT(std::abs(sum_ekf[1] / n_pts), 0.01);
  for (int k = 0; k < 7; ++k) EXPECT_LT(abs_err_ekf[k], 1.5 * abs_err_lm[k] + 1e-9) << names[k];
}

TEST(OutlierFlags, FlagsOnlyTheBadView) {
  const std::vector<double> rms{0.40, 0.42, 0.38, 0.45, 1.6, 0.41, 0.39};
  const auto f = flag_outlier_views(rms);
  for (size_t i = 0; i < rms.size(); ++i) EXPECT_EQ(f[i], i == 4) << i;
  EXPECT_EQ(flag_outlier_views({0.4, 0.41, 0.42, 0.43}), std::vector<bool>(4, false));
}

}  // namespace
}  // namespace stereoguide::calib
