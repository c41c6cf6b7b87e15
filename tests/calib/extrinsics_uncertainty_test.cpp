// The extrinsics' 1σ (extrinsics_uncertainty.hpp) against the spread it predicts: corners of a
// known rig projected exactly, Gaussian noise added, cv::stereoCalibrate (CALIB_FIX_INTRINSIC, the
// step calibrate_stereo runs) repeated over noise draws; the empirical standard deviations of the
// rotation, T and baseline must match the predicted σ.
#include "stereoguide/calib/extrinsics_uncertainty.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/sim/default_scenes.hpp"

namespace stereoguide::calib {
namespace {

TEST(ExtrinsicsUncertainty, PredictedSigmaMatchesTheSpreadOverNoiseDraws) {
  const StereoRig rig = sim::humanoid_head_rig();
  const BoardSpec board{};
  const std::vector<cv::Point3f> object = board.object_points();
  const auto views = sim::default_chessboard_views(sim::Chessboard{}, 12);
  constexpr double kNoisePx = 0.3;
  constexpr int kTrials = 60;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, kNoisePx);
  std::vector<Eigen::Vector3d> angle_errors_deg, T_errors_m;
  std::vector<double> baseline_errors_m;
  Eigen::Vector3d predicted_rot = Eigen::Vector3d::Zero(), predicted_T = Eigen::Vector3d::Zero();
  double predicted_baseline = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    StereoCornerSet corners;
    corners.image_size = rig.image_size();
    std::vector<std::vector<cv::Point3f>> obj;
    std::vector<std::vector<cv::Point2f>> ql, qr;
    for (const auto& view : views) {
      StereoCornerPair pair;
      for (const cv::Point3f& p : object) {
        const Eigen::Vector3d p_left = view.T_left_board * Eigen::Vector3d(p.x, p.y, p.z);
        const Eigen::Vector2d l = rig.left.project(p_left);
        const Eigen::Vector2d r = rig.right.project(rig.T_right_left * p_left);
        pair.q_left.emplace_back(static_cast<float>(l.x() + noise(rng)),
                                 static_cast<float>(l.y() + noise(rng)));
        pair.q_right.emplace_back(static_cast<float>(r.x() + noise(rng)),
                                  static_cast<float>(r.y() + noise(rng)));
      }
      obj.push_back(object);
      ql.push_back(pair.q_left);
      qr.push_back(pair.q_right);
      corners.pairs.push_back(pair);
    }
    cv::Mat K1 = rig.left.camera_matrix(), D1 = rig.left.dist_coeffs();
    cv::Mat K2 = rig.right.camera_matrix(), D2 = rig.right.dist_coeffs();
    cv::Mat R, T, E, F;
    cv::stereoCalibrate(obj, ql, qr, K1, D1, K2, D2, rig.image_size(), R, T, E, F,
                        cv::CALIB_FIX_INTRINSIC);
    StereoRig estimate = rig;
    Eigen::Matrix3d R_e;
    Eigen::Vector3d T_e;
    cv::cv2eigen(R, R_e);
    cv::cv2eigen(T, T_e);
    estimate.T_right_left.linear() = R_e;
    estimate.T_right_left.translation() = T_e;
    const Eigen::AngleAxisd d(R_e * rig.T_right_left.linear().transpose());
    angle_errors_deg.push_back(d.angle() * d.axis() / kDeg);
    T_errors_m.push_back(T_e - rig.T_right_left.translation());
    baseline_errors_m.push_back(T_e.norm() - rig.baseline_m());
    const auto sigma = stereo_extrinsics_uncertainty(estimate, corners, board);
    ASSERT_TRUE(sigma) << sigma.message();
    EXPECT_NEAR(sigma.value().residual_sigma_px, kNoisePx, 0.1 * kNoisePx);
    predicted_rot += sigma.value().sigma_rotation_deg / kTrials;
    predicted_T += sigma.value().sigma_T_m / kTrials;
    predicted_baseline += sigma.value().sigma_baseline_m / kTrials;
  }
  const auto rms = [](const auto& values, int i) {
    double s = 0;
    for (const auto& v : values) s += v(i) * v(i);
    return std::sqrt(s / static_cast<double>(values.size()));
  };
  double baseline_rms = 0;
  for (double e : baseline_errors_m) baseline_rms += e * e;
  baseline_rms = std::sqrt(baseline_rms / kTrials);
  // 60 draws: an empirical σ is within ±25 % of the true one with > 95 % probability.
  for (int i = 0; i < 3; ++i) {
    const double rot = rms(angle_errors_deg, i), t = rms(T_errors_m, i);
    std::cerr << "[sim-result] axis " << i << ": rotation sigma predicted " << predicted_rot(i)
              << " deg, measured " << rot << " deg; T sigma predicted " << predicted_T(i)
              << " m, measured " << t << " m\n";
    EXPECT_NEAR(rot / predicted_rot(i), 1.0, 0.3) << i;
    EXPECT_NEAR(t / predicted_T(i), 1.0, 0.3) << i;
  }
  std::cerr << "[sim-result] baseline sigma predicted " << predicted_baseline << " m, measured "
            << baseline_rms << " m\n";
  EXPECT_NEAR(baseline_rms / predicted_baseline, 1.0, 0.3);
}

TEST(ExtrinsicsUncertainty, TooFewCornersIsAFailureValue) {
  const StereoRig rig = sim::humanoid_head_rig();
  StereoCornerSet corners;
  corners.pairs.push_back({});
  EXPECT_FALSE(stereo_extrinsics_uncertainty(rig, corners, BoardSpec{}));
}

}  // namespace
}  // namespace stereoguide::calib
