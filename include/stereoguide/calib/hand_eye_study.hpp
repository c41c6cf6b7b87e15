#pragma once
// The general AX = XB hand-eye problem for users whose arm moves also rotate (issue 3):
// cv::calibrateHandEye with its five methods, and a seeded Monte-Carlo study on synthetic poses.
// Names: T_gripper_camera (X) maps camera points to the gripper frame; cv's "cam2gripper".
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace stereoguide::calib {

enum class HandEyeMethod { tsai, park, horaud, andreff, daniilidis };
const std::vector<HandEyeMethod>& all_hand_eye_methods();
std::string to_string(HandEyeMethod m);

// cv::calibrateHandEye (throws cv::Exception when OpenCV gives up): from T_base_gripper_i (robot
// kinematics) and T_camera_target_i (e.g. solvePnP of a board), X = T_gripper_camera.
Eigen::Isometry3d solve_hand_eye(const std::vector<Eigen::Isometry3d>& T_base_gripper,
                                 const std::vector<Eigen::Isometry3d>& T_camera_target,
                                 HandEyeMethod method);

struct HandEyeStudyOptions {
  int trials = 100;
  int poses = 10;
  double rotation_noise_deg = 0.1;     // on each T_camera_target (random axis, Gaussian angle)
  double translation_noise_m = 0.001;  // per axis, Gaussian
  std::uint64_t seed = 1;
};

struct HandEyeErrorStats {
  HandEyeMethod method;
  double rotation_max_deg = 0, rotation_mean_deg = 0, rotation_std_deg = 0;
  double translation_max_m = 0, translation_mean_m = 0, translation_std_m = 0;
  int failures = 0;  // trials where cv::calibrateHandEye threw (excluded from the statistics)
};

// Trial i (seeded from (seed, i); trials in parallel, results independent of thread count): a
// random true X (rotation up to 60°, offset up to 0.2 m), a random target 0.5–1 m in front of the
// camera, `poses` random gripper poses (rotations up to 45° about random axes), noisy
// T_camera_target.
std::vector<HandEyeErrorStats> run_hand_eye_study(const HandEyeStudyOptions& options);

}  // namespace stereoguide::calib
