#include "stereoguide/geometry/triangulation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "geometry/test_rigs.hpp"

namespace stereoguide {
namespace {

using testing::humanoid_rig;

struct Pixels {
  Eigen::Vector2d left, right;
};
Pixels observe(const StereoRig& rig, const Eigen::Vector3d& p_left) {
  return {rig.left.project(p_left), rig.right.project(rig.T_right_left * p_left)};
}

TEST(Triangulation, ExactPixelsGiveTheExactPointBothWays) {
  const StereoRig rig = humanoid_rig();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.1, 0.2, 1.0), Eigen::Vector3d(-0.8, 0.5, 3.0),
                                   Eigen::Vector3d(0.4, -0.3, 6.0)}) {
    const auto q = observe(rig, p);
    const auto lin = triangulate_linear(rig, q.left, q.right);
    const auto mid = triangulate_midpoint(rig, q.left, q.right);
    ASSERT_TRUE(lin && mid);
    EXPECT_NEAR((lin->p_left - p).norm(), 0, 1e-9 * p.z());
    EXPECT_NEAR((mid->p_left - p).norm(), 0, 1e-9 * p.z());
    EXPECT_LT(lin->reprojection_rms_px(), 1e-7);
  }
}

TEST(Triangulation, NoisyPixelsScatterAsTheCovariancePredicts) {
  const StereoRig rig = humanoid_rig();
  const Eigen::Vector3d p(0.3, 0.4, 2.5);
  const auto q = observe(rig, p);
  const double sigma = 0.3;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, sigma);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d nl(noise(rng), noise(rng)), nr(noise(rng), noise(rng));
    const auto t = triangulate_linear(rig, q.left + nl, q.right + nr);
    ASSERT_TRUE(t);
    const Eigen::Vector3d e = t->p_left - p;
    scatter += e * e.transpose();
  }
  scatter /= n;
  const Eigen::Matrix3d predicted = triangulation_covariance(rig, p, sigma);
  // Depth variance dominates; Monte-Carlo with 4000 samples is good to a few per cent.
  EXPECT_NEAR(scatter(2, 2) / predicted(2, 2), 1.0, 0.1);
  EXPECT_NEAR(scatter(0, 0) / predicted(0, 0), 1.0, 0.1);
}

TEST(Triangulation, PointsBehindTheCamerasAreRejected) {
  const StereoRig rig = humanoid_rig();
  const auto q = observe(rig, Eigen::Vector3d(0.1, 0.1, 2.0));
  // Swapping the pixels' disparity sign puts the intersection behind the rig.
  const Eigen::Vector2d swapped_right = q.left + (q.left - q.right) * 3;
  EXPECT_FALSE(triangulate_midpoint(rig, q.left, swapped_right));
  EXPECT_FALSE(triangulate_linear(rig, q.left, swapped_right));
}

}  // namespace
}  // namespace stereoguide
