// Unit tests of the hand-eye core: rsd (B Eq. 1), the image-to-robot map (B Eq. 3–5) and its
// updates, and the sub-pixel plate-corner refiner against rendered plates.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "stereoguide/handeye/corner_refiner.hpp"
#include "stereoguide/handeye/image_robot_map.hpp"
#include "stereoguide/handeye/relative_disparity.hpp"
#include "stereoguide/sim/active_head.hpp"

using namespace stereoguide;
using namespace stereoguide::handeye;

namespace {
const ImageCentres kCentres{{383.5, 287.5}, {383.5, 287.5}};
StereoPixel px(double ul, double vl, double ur, double vr) { return {{ul, vl}, {ur, vr}}; }
}  // namespace

TEST(RelativeDisparity, ZeroWhenPointsCoincideForEveryRatioMode) {
  const StereoPixel p = px(500, 400, 300, 420);
  for (RatioMode m : {RatioMode::per_point, RatioMode::common_fit, RatioMode::unity}) {
    RsdOptions o;
    o.ratio = m;
    const auto e = pseudo_image_error(p, p, {}, kCentres, o);
    ASSERT_TRUE(e) << to_string(m);
    EXPECT_NEAR(e.value->norm(), 0.0, 1e-12);
  }
}

TEST(RelativeDisparity, PerPointMatchesEquationOne) {
  const StereoPixel t = px(500, 400, 300, 420), f = px(480, 380, 290, 395);
  RsdOptions o;
  o.ratio = RatioMode::per_point;
  const auto rsd = relative_stereo_disparity(t, f, {}, kCentres, o);
  ASSERT_TRUE(rsd);
  const double ult = 500 - 383.5, ulf = 480 - 383.5, urt = 300 - 383.5, urf = 290 - 383.5;
  const double vlt = 400 - 287.5, vrt = 420 - 287.5, vlf = 380 - 287.5, vrf = 395 - 287.5;
  EXPECT_NEAR(*rsd.value, (ult - ulf) - ((vlt / vrt) * urt - (vlf / vrf) * urf), 1e-12);
}

TEST(RelativeDisparity, IllConditionedRatioIsRefusedNotGuessed) {
  const StereoPixel t = px(500, 288, 300, 289),
                    f = px(480, 380, 290, 395);  // target on the centre row
  RsdOptions o;
  o.ratio = RatioMode::per_point;
  const auto e = pseudo_image_error(t, f, {}, kCentres, o);
  EXPECT_FALSE(e);
  ASSERT_TRUE(e.failure);
  EXPECT_EQ(*e.failure, RsdFailure::ratio_ill_conditioned);
  // common_fit uses static auxiliary points with large |v| instead.
  o.ratio = RatioMode::common_fit;
  const std::vector<StereoPixel> aux{px(450, 450, 260, 450 * 0 + 287.5 + (450 - 287.5) / 1.02)};
  const auto s = magnification_ratio(t, f, aux, kCentres, o);
  ASSERT_TRUE(s);
  EXPECT_NEAR(*s.value, 1.02, 1e-9);
}

TEST(ImageRobotMap, ThreeOrthogonalMovesRecoverM) {
  Eigen::Matrix3d M;
  M << 2000, 150, -300, -80, 1900, 400, 500, -60, 900;
  std::vector<MapMove> moves;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = 0.01 * Eigen::Vector3d::Unit(i);
    moves.push_back({d, -M * d});
  }
  const auto map = ImageRobotMap::from_moves(moves);
  ASSERT_TRUE(map);
  EXPECT_LT((map->M() - M).norm() / M.norm(), 1e-12);
  const Eigen::Vector3d w(0.01, -0.02, 0.005);
  EXPECT_LT((*map->solve(M * w) - w).norm(), 1e-12);
  map->predict(w);
}

TEST(ImageRobotMap, DegenerateMovesAndNearSingularMapAreRefused) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity() * 1000;
  std::vector<MapMove> moves;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d(0.01 * (i + 1), 0, 0);  // all along x
    moves.push_back({d, -M * d});
  }
  EXPECT_FALSE(ImageRobotMap::from_moves(moves));
  Eigen::Matrix3d S = M;
  S(2, 2) = 1e-3;  // rsd row carries (almost) nothing
  const ImageRobotMap near_singular(S);
  EXPECT_FALSE(near_singular.well_conditioned());
  EXPECT_FALSE(near_singular.solve(Eigen::Vector3d(1, 2, 3)));
}

TEST(ImageRobotMap, BroydenSatisfiesTheSecantConditionAndZoomScales) {
  Eigen::Matrix3d M0 = Eigen::Matrix3d::Identity() * 1000;
  ImageRobotMap map(M0);
  Eigen::Matrix3d Mtrue;
  Mtrue << 1100, 50, 0, 0, 950, 30, 100, 0, 800;
  const Eigen::Vector3d d(0.004, -0.002, 0.003);
  map.update({d, -Mtrue * d}, MapUpdate::broyden);
  EXPECT_LT((-map.M() * d - (-Mtrue * d)).norm(), 1e-9);
  const Eigen::Matrix3d before = map.M();
  map.apply_zoom(1.8);
  EXPECT_LT((map.M() - 1.8 * before).norm(), 1e-9);
}

TEST(ImageRobotMap, RlsConvergesOnNoisyMovesAndBeatsBroyden) {
  Eigen::Matrix3d Mtrue;
  Mtrue << 2000, 150, -300, -80, 1900, 400, 500, -60, 900;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.1);  // px
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  double err_broyden = 0, err_rls = 0;
  for (int rep = 0; rep < 20; ++rep) {
    const Eigen::Matrix3d M0 = Mtrue * 1.1;  // 10 % off
    ImageRobotMap b(M0), r(M0);
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector3d d(u(rng), u(rng), u(rng));
      const Eigen::Vector3d de = -Mtrue * d + Eigen::Vector3d(n(rng), n(rng), n(rng));
      b.update({d, de}, MapUpdate::broyden);
      r.update({d, de}, MapUpdate::rls);
    }
    err_broyden += (b.M() - Mtrue).norm() / Mtrue.norm();
    err_rls += (r.M() - Mtrue).norm() / Mtrue.norm();
  }
  EXPECT_LT(err_rls / 20, 0.01);
  EXPECT_LT(err_rls, err_broyden);
}

// A plate rendered by the simulator's ray caster at 2 m: the refined corner must match the true
// projection of the plate's geometric (sharp) corner to well under a pixel despite the rounding.
TEST(CornerRefiner, RenderedRoundedPlateCornerMatchesTruth) {
  sim::ActiveHeadConfig hc;
  hc.render.noise_sigma = 1.5;
  hc.render.blur_sigma_px = 0.6;
  sim::Scene scene;
  scene.floor.enabled = false;
  scene.background_rgb = {0.72, 0.72, 0.70};
  sim::Plate plate;
  plate.thickness_m = 0.001;
  plate.T_world_plate.linear() << 0, 0, -1, -1, 0, 0, 0, 1,
      0;  // facing the head (at the origin, looking +x)
  plate.T_world_plate.translation() = Eigen::Vector3d(2.0, 0.05, -0.05);
  scene.plates.push_back(plate);
  sim::ActiveHead head(hc, [&] { return scene; });
  const Eigen::Vector3d corners[2] = {
      plate.T_world_plate * Eigen::Vector3d(0, 0, 0),
      plate.T_world_plate * Eigen::Vector3d(plate.width_m, plate.height_m, 0)};
  for (auto cam : {robot::HeadCamera::left, robot::HeadCamera::right})
    head.set_pan_tilt(cam, head.pan_tilt_toward(cam, Eigen::Vector3d(2.0, 0, 0)));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> off(-2.0, 2.0);
  double sum2 = 0;
  int n = 0;
  for (double focal : {25.0, 45.0}) {
    head.set_focal_mm(focal);
    for (const Eigen::Vector3d& c : corners) {
      for (auto cam : {robot::HeadCamera::left, robot::HeadCamera::right}) {
        const Eigen::Vector2d q = *head.project(cam, c);
        const Eigen::Vector2d guess = q + Eigen::Vector2d(off(rng), off(rng));
        const cv::Rect rect(static_cast<int>(guess.x()) - 14, static_cast<int>(guess.y()) - 14, 29,
                            29);
        const auto patches = head.capture_patches(
            cam == robot::HeadCamera::left ? std::vector<cv::Rect>{rect} : std::vector<cv::Rect>{},
            cam == robot::HeadCamera::right ? std::vector<cv::Rect>{rect}
                                            : std::vector<cv::Rect>{});
        const auto& p = cam == robot::HeadCamera::left ? patches.left[0] : patches.right[0];
        const CornerOutcome o = refine_corner(p.image, p.rect, guess);
        ASSERT_TRUE(o) << "focal " << focal << " " << to_string(*o.failure) << " q "
                       << q.transpose() << " mean " << cv::mean(p.image)[0];
        const double err = (o.value->q_px - q).norm();
        EXPECT_LT(err, 0.5) << "focal " << focal;
        sum2 += err * err;
        ++n;
      }
    }
  }
  EXPECT_LT(std::sqrt(sum2 / n), 0.3);
}

TEST(CornerRefiner, FlatPatchHasNoCorner) {
  cv::Mat flat(29, 29, CV_8UC3, cv::Scalar(120, 120, 120));
  const CornerOutcome o = refine_corner(flat, cv::Rect(100, 100, 29, 29), {114, 114});
  EXPECT_FALSE(o);
  ASSERT_TRUE(o.failure);
  EXPECT_EQ(*o.failure, CornerFailure::no_edges);
}
