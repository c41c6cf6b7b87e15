#pragma once
// Synthetic calibration data with known truth: exactly projected chessboard corners plus Gaussian
// pixel noise (the renderer-based variant is in docs/results/calib.md's to-do list).
#include <random>
#include <vector>

#include "stereoguide/calib/chessboard.hpp"
#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::testing {

// A 640×480 stereo rig with strong barrel distortion and a 0.12 m baseline.
inline StereoRig strong_distortion_rig() {
  StereoRig rig;
  rig.left.fx = 620;
  rig.left.fy = 615;
  rig.left.cx = 326;
  rig.left.cy = 244;
  rig.left.dist = {-0.38, 0.18, 0, 0, -0.04, 0, 0, 0};
  rig.left.width = 640;
  rig.left.height = 480;
  rig.right = rig.left;
  rig.right.fx = 628;
  rig.right.fy = 624;
  rig.right.cx = 318;
  rig.right.cy = 238;
  rig.right.dist = {-0.34, 0.14, 0, 0, -0.02, 0, 0, 0};
  rig.T_right_left = Eigen::Isometry3d::Identity();
  rig.T_right_left.linear() =
      Eigen::AngleAxisd(0.03, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  rig.T_right_left.translation() = Eigen::Vector3d(-0.12, 0.002, 0.001);
  return rig;
}

// `views` board poses in front of the rig (tilts up to ±35°, 0.45–0.75 m), corners projected in
// both cameras with `noise_px` Gaussian noise; views where a corner leaves either image are
// redrawn.
inline calib::StereoCornerSet synthetic_corners(const StereoRig& rig, const calib::BoardSpec& board,
                                                int views, double noise_px, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> n(0, noise_px);
  calib::StereoCornerSet set;
  set.image_size = rig.image_size();
  const auto obj = board.object_points();
  const Eigen::Vector3d centre(0.5 * (board.cols - 1) * board.square_m,
                               0.5 * (board.rows - 1) * board.square_m, 0);
  while (static_cast<int>(set.pairs.size()) < views) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(0.6 * u(rng), Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(0.6 * u(rng), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(0.5 * u(rng), Eigen::Vector3d::UnitZ()))
                     .toRotationMatrix();
    const double z = 0.45 + 0.1 * u(rng);
    T.translation() = Eigen::Vector3d(0.14 * u(rng) - 0.06, 0.1 * u(rng), z) - T.linear() * centre;
    calib::StereoCornerPair pair;
    bool ok = true;
    for (const auto& p : obj) {
      const Eigen::Vector3d p_left = T * Eigen::Vector3d(p.x, p.y, p.z);
      const Eigen::Vector3d p_right = rig.T_right_left * p_left;
      if (p_left.z() <= 0.1 || p_right.z() <= 0.1) {
        ok = false;
        break;
      }
      const Eigen::Vector2d ql = rig.left.project(p_left) + Eigen::Vector2d(n(rng), n(rng));
      const Eigen::Vector2d qr = rig.right.project(p_right) + Eigen::Vector2d(n(rng), n(rng));
      if (!rig.left.contains(ql, 5) || !rig.right.contains(qr, 5)) {
        ok = false;
        break;
      }
      pair.q_left.emplace_back(static_cast<float>(ql.x()), static_cast<float>(ql.y()));
      pair.q_right.emplace_back(static_cast<float>(qr.x()), static_cast<float>(qr.y()));
    }
    if (!ok) continue;
    pair.left_name = "synthetic_l" + std::to_string(set.pairs.size());
    pair.right_name = "synthetic_r" + std::to_string(set.pairs.size());
    set.pairs.push_back(std::move(pair));
  }
  return set;
}

}  // namespace stereoguide::testing
