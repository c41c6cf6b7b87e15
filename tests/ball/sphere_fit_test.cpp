// Silhouette cone and stereo sphere fit against exact silhouettes from the simulator's truth
// (sim::sphere_view: boundary points through the real lens), with and without pixel noise.
#include "stereoguide/ball/sphere_fit.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "ball_scene.hpp"
#include "stereoguide/geometry/triangulation.hpp"
#include "stereoguide/sim/truth.hpp"

namespace stereoguide::ball::testing {
namespace {

struct Views {
  sim::SphereView left, right;
  Eigen::Vector3d center_left;
};

Views views_of(const Eigen::Vector3d& ball_world, double radius_m) {
  const StereoRig rig = ball_test_rig();
  const Eigen::Isometry3d T = ball_test_pose();
  sim::Sphere s;
  s.center_world = ball_world;
  s.radius_m = radius_m;
  return {sim::sphere_view(s, rig.left, T), sim::sphere_view(s, rig.right, T * rig.T_left_right()),
          T.inverse() * ball_world};
}

TEST(SilhouetteCone, RecoversTheCentreDirectionOffAxisExactly) {
  const StereoRig rig = ball_test_rig();
  const Views v = views_of(ball_in_view(1.2, 0.38, 0.28), 0.05);  // near the image corner
  const auto cone = fit_silhouette_cone(rig.left, v.left.silhouette_px);
  ASSERT_TRUE(cone);
  EXPECT_LT((cone->center_projection_px - *v.left.center_px).norm(), 1e-6);
  EXPECT_NEAR(std::sin(cone->half_angle_rad), 0.05 / v.center_left.norm(), 1e-9);
  // The silhouette's centre is biased outward here; that is what the cone fit removes.
  EXPECT_GT((*v.left.ellipse_center_px - *v.left.center_px).norm(), 0.3);
}

TEST(SphereFitStereo, ExactSilhouettesGiveTheExactSphere) {
  const StereoRig rig = ball_test_rig();
  for (const auto& p : {ball_in_view(1.0, 0.35, -0.25), ball_in_view(2.0, 0.0, 0.0),
                        ball_in_view(3.0, -0.4, 0.2)}) {
    const Views v = views_of(p, 0.05);
    const auto est = fit_sphere_stereo(rig, v.left.silhouette_px, v.right.silhouette_px);
    ASSERT_TRUE(est);
    EXPECT_LT((est->center_left - v.center_left).norm(), 1e-7);
    EXPECT_NEAR(est->radius_m, 0.05, 1e-8);
    EXPECT_LT(est->rms_px, 1e-5);
  }
}

TEST(SphereFitStereo, NoisyEdgesGiveAnHonestCovariance) {
  const StereoRig rig = ball_test_rig();
  const Views v = views_of(ball_in_view(2.0, 0.2, 0.1), 0.05);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  constexpr int kTrials = 200;
  for (int t = 0; t < kTrials; ++t) {
    auto l = v.left.silhouette_px, r = v.right.silhouette_px;
    for (auto& q : l) q += Eigen::Vector2d(noise(rng), noise(rng));
    for (auto& q : r) q += Eigen::Vector2d(noise(rng), noise(rng));
    const auto est = fit_sphere_stereo(rig, l, r);
    ASSERT_TRUE(est);
    const Eigen::Vector3d e = est->center_left - v.center_left;
    scatter += e * e.transpose() / kTrials;
    predicted += est->covariance_left / kTrials;
  }
  // Depth variance dominates; the predicted one agrees with the scatter within 40 %.
  EXPECT_NEAR(std::sqrt(scatter(2, 2)), std::sqrt(predicted(2, 2)),
              0.4 * std::sqrt(predicted(2, 2)));
}

TEST(SphereFitStereo, BiasOfTriangulatingSilhouetteCentres) {
  // The naive alternative: triangulate the silhouettes' ellipse centres. Its error off-axis is a
  // systematic bias (no noise here), which the sphere fit does not have.
  const StereoRig rig = ball_test_rig();
  const Views v = views_of(ball_in_view(1.0, 0.38, 0.28), 0.05);
  const auto naive = triangulate_linear(rig, *v.left.ellipse_center_px, *v.right.ellipse_center_px);
  ASSERT_TRUE(naive);
  const double bias_mm = 1e3 * (naive->p_left - v.center_left).norm();
  RecordProperty("naive_bias_mm_at_1m_corner", std::to_string(bias_mm));
  std::printf("[ball] triangulated silhouette centres, 1 m, near the image corner: bias %.2f mm\n",
              bias_mm);
  EXPECT_GT(bias_mm, 1.0);
}

}  // namespace
}  // namespace stereoguide::ball::testing
