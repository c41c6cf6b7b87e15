#include "stereoguide/calib/hand_eye_study.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <optional>
#include <random>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/monte_carlo.hpp"
#include "stereoguide/core/sample_statistics.hpp"
#include "stereoguide/geometry/opencv_pose.hpp"
#include "stereoguide/geometry/rigid_transform.hpp"

namespace stereoguide::calib {

const std::vector<HandEyeMethod>& all_hand_eye_methods() {
  static const std::vector<HandEyeMethod> m{HandEyeMethod::tsai, HandEyeMethod::park,
                                            HandEyeMethod::horaud, HandEyeMethod::andreff,
                                            HandEyeMethod::daniilidis};
  return m;
}

std::string to_string(HandEyeMethod m) {
  switch (m) {
    case HandEyeMethod::tsai:
      return "tsai";
    case HandEyeMethod::park:
      return "park";
    case HandEyeMethod::horaud:
      return "horaud";
    case HandEyeMethod::andreff:
      return "andreff";
    case HandEyeMethod::daniilidis:
      return "daniilidis";
  }
  return "?";
}

namespace {
cv::HandEyeCalibrationMethod cv_method(HandEyeMethod m) {
  switch (m) {
    case HandEyeMethod::tsai:
      return cv::CALIB_HAND_EYE_TSAI;
    case HandEyeMethod::park:
      return cv::CALIB_HAND_EYE_PARK;
    case HandEyeMethod::horaud:
      return cv::CALIB_HAND_EYE_HORAUD;
    case HandEyeMethod::andreff:
      return cv::CALIB_HAND_EYE_ANDREFF;
    case HandEyeMethod::daniilidis:
      return cv::CALIB_HAND_EYE_DANIILIDIS;
  }
  return cv::CALIB_HAND_EYE_TSAI;
}
}  // namespace

Eigen::Isometry3d solve_hand_eye(const std::vector<Eigen::Isometry3d>& T_base_gripper,
                                 const std::vector<Eigen::Isometry3d>& T_camera_target,
                                 HandEyeMethod method) {
  SG_EXPECTS(T_base_gripper.size() == T_camera_target.size() && T_base_gripper.size() >= 3);
  std::vector<cv::Mat> Rg, tg, Rc, tc;
  auto to_cv = [](const Eigen::Isometry3d& T, std::vector<cv::Mat>& Rs, std::vector<cv::Mat>& ts) {
    OpenCvPose pose = opencv_from_isometry(T);  // fresh matrices: push_back shares buffers
    Rs.push_back(pose.R);
    ts.push_back(pose.t);
  };
  for (size_t i = 0; i < T_base_gripper.size(); ++i) {
    to_cv(T_base_gripper[i], Rg, tg);
    to_cv(T_camera_target[i], Rc, tc);
  }
  cv::Mat R, t;
  cv::calibrateHandEye(Rg, tg, Rc, tc, R, t, cv_method(method));
  return isometry_from_opencv(R, t);
}

namespace {

Eigen::Matrix3d random_rotation(std::mt19937_64& rng, double max_angle_rad) {
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(-max_angle_rad, max_angle_rad);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  return Eigen::AngleAxisd(u(rng), axis).toRotationMatrix();
}

// One method's error in one trial; nullopt where OpenCV gave up on the trial.
struct MethodError {
  double rot_deg = 0, trans_m = 0;
};
struct TrialErrors {
  std::vector<std::optional<MethodError>> per_method;  // in all_hand_eye_methods() order
};

TrialErrors run_trial(const HandEyeStudyOptions& o, int trial) {
  std::seed_seq seq{static_cast<std::uint64_t>(o.seed), static_cast<std::uint64_t>(trial)};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> n(0, 1);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();  // T_gripper_camera
  X.linear() = random_rotation(rng, 60.0 * kPi / 180);
  X.translation() = 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng)) / std::sqrt(3.0);
  // Target fixed in the base frame, in front of the camera at the first pose.
  Eigen::Isometry3d T_base_gripper0 = Eigen::Isometry3d::Identity();
  T_base_gripper0.translation() = Eigen::Vector3d(0.5, 0, 0.5);
  Eigen::Isometry3d T_camera_target0 = Eigen::Isometry3d::Identity();
  T_camera_target0.linear() = random_rotation(rng, 0.5);
  T_camera_target0.translation() =
      Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.75 + 0.25 * u(rng));
  const Eigen::Isometry3d T_base_target = T_base_gripper0 * X * T_camera_target0;
  std::vector<Eigen::Isometry3d> Tg, Tc;
  for (int k = 0; k < o.poses; ++k) {
    Eigen::Isometry3d T_bg = T_base_gripper0;
    T_bg.linear() = T_base_gripper0.linear() * random_rotation(rng, 45.0 * kPi / 180);
    T_bg.translation() += 0.15 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    Eigen::Isometry3d T_ct = (T_bg * X).inverse() * T_base_target;
    // Measurement noise on the camera-to-target pose.
    const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    T_ct.linear() =
        Eigen::AngleAxisd(o.rotation_noise_deg * kPi / 180 * n(rng), axis).toRotationMatrix() *
        T_ct.linear();
    T_ct.translation() += o.translation_noise_m * Eigen::Vector3d(n(rng), n(rng), n(rng));
    Tg.push_back(T_bg);
    Tc.push_back(T_ct);
  }
  TrialErrors e;
  for (const auto m : all_hand_eye_methods()) {
    try {
      const Eigen::Isometry3d Xh = solve_hand_eye(Tg, Tc, m);
      e.per_method.push_back(
          MethodError{.rot_deg = rotation_angle_between(Xh.linear(), X.linear()) * 180 / kPi,
                      .trans_m = (Xh.translation() - X.translation()).norm()});
    } catch (const cv::Exception&) {  // OpenCV gives up on this trial (e.g. a singular rotation)
      e.per_method.push_back(std::nullopt);
    }
  }
  return e;
}

}  // namespace

std::vector<HandEyeErrorStats> run_hand_eye_study(const HandEyeStudyOptions& o) {
  SG_EXPECTS(o.trials >= 1 && o.poses >= 3);
  // Trial i seeds its generator from seed_seq{seed, i} (run_trial), as before the shared runner.
  const std::vector<TrialErrors> results = run_trials(o.trials, 0, o.seed, [&](const Trial& t) {
                                             return run_trial(o, t.index);
                                           }).value();
  std::vector<HandEyeErrorStats> out;
  const auto& methods = all_hand_eye_methods();
  for (size_t k = 0; k < methods.size(); ++k) {
    HandEyeErrorStats s;
    s.method = methods[k];
    std::vector<double> rot_deg, trans_m;
    for (const auto& r : results) {
      if (const auto& e = r.per_method[k]) {
        rot_deg.push_back(e->rot_deg);
        trans_m.push_back(e->trans_m);
      } else {
        ++s.failures;
      }
    }
    // Every trial failed: no statistic; the fields keep their 0 and `failures` says why.
    if (const auto r = summarize_sample(rot_deg)) {
      s.rotation_max_deg = r->max;
      s.rotation_mean_deg = r->mean;
      s.rotation_std_deg = r->std;
    }
    if (const auto t = summarize_sample(trans_m)) {
      s.translation_max_m = t->max;
      s.translation_mean_m = t->mean;
      s.translation_std_m = t->std;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace stereoguide::calib
