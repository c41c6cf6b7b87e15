// The right image as witness of the rig (stairs/stereo_consistency.hpp): a pair whose epipolar
// geometry no longer holds must not give a confident stair. Misalignment is made the way it
// happens: the left image shifted by whole rows (a cropped or re-timed capture), and a right
// camera turned after calibration.
#include "stereoguide/stairs/stereo_consistency.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "stairs/stair_scene_support.hpp"
#include "stereoguide/stairs/stair_detector.hpp"

namespace sg = stereoguide;

namespace {

// The image moved down by `rows` (the top rows repeat the first one): content at v appears at
// v + rows.
cv::Mat shifted_down(const cv::Mat& img, int rows) {
  cv::Mat out;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, 0, 0, 1, rows);
  cv::warpAffine(img, out, M, img.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  return out;
}

struct Pair {
  sg::testing::HeadSample head;
  sg::sim::StereoImages img;
};

Pair default_pair(double distance_m, double yaw_deg, std::uint64_t seed) {
  auto scene = sg::sim::default_stair_scene(distance_m, yaw_deg, 3);
  scene.spheres.clear();
  Pair p{sg::testing::default_head(), {}};
  p.img = sg::testing::render(scene, p.head, seed);
  return p;
}

}  // namespace

TEST(StereoConsistency, AFittingRigPutsTheCornersOnTheirEpipolarCurves) {
  for (const auto& [d, yaw, seed] : {std::tuple{1.5, 0.0, 1}, {2.5, 20.0, 2}, {3.2, -25.0, 3}}) {
    const auto p = default_pair(d, yaw, seed);
    const auto obs = sg::stairs::detect_stairs(p.head.rig, p.img.left, p.img.right);
    ASSERT_TRUE(obs.found) << d << ": " << obs.reason;
    ASSERT_TRUE(obs.epipolar_error_px) << d;
    EXPECT_LT(*obs.epipolar_error_px, 0.5) << d;
    EXPECT_TRUE(obs.warnings.empty()) << d << ": " << obs.warnings.front();
  }
}

// Measured before the check: 40 rows gave found, 1.757 m for 2.000 m with a 25 µm σ.
TEST(StereoConsistency, ALeftImageShiftedByRowsIsNotAConfidentStair) {
  const auto p = default_pair(2.0, 0.0, 4);
  for (const int rows : {8, 20, 40}) {
    const auto obs =
        sg::stairs::detect_stairs(p.head.rig, shifted_down(p.img.left, rows), p.img.right);
    EXPECT_FALSE(obs.found) << rows;
    // The off-plane check compares the left image with the floor-warped right one, so a shift
    // can fail it too (20 rows did); the reason must still name the misalignment, not "on the
    // floor plane".
    ASSERT_TRUE(obs.baseline_px) << rows << ": " << obs.reason;
    EXPECT_NE(obs.reason.find("epipolar"), std::string::npos) << rows << ": " << obs.reason;
    ASSERT_TRUE(obs.epipolar_error_px) << rows;
    EXPECT_NEAR(*obs.epipolar_error_px, rows, 0.25 * rows) << rows;
  }
}

// Between "fits" and "contradicts": a 1.5-row shift is reported, and the stair still is.
TEST(StereoConsistency, ASmallMisfitIsAWarningBesideTheMeasurement) {
  const auto p = default_pair(2.0, 10.0, 5);
  cv::Mat left;
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, 0, 0, 1, 1.5);
  cv::warpAffine(p.img.left, left, M, p.img.left.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  const auto obs = sg::stairs::detect_stairs(p.head.rig, left, p.img.right);
  ASSERT_TRUE(obs.found) << obs.reason;
  ASSERT_EQ(obs.warnings.size(), 1u);
  EXPECT_NE(obs.warnings[0].find("epipolar"), std::string::npos) << obs.warnings[0];
  ASSERT_TRUE(obs.epipolar_error_px);
  EXPECT_NEAR(*obs.epipolar_error_px, 1.5, 0.4);
}

TEST(StereoConsistency, CurveDistanceIsZeroOnTheCurveAndTheOffsetAcrossIt) {
  const auto head = sg::testing::default_head();
  const auto& rig = head.rig;
  const Eigen::Vector3d p_left(0.2, 0.3, 2.5);
  const auto ql = rig.left.project_if_in_front(p_left);
  const auto qr = rig.right.project_if_in_front(rig.T_right_left * p_left);
  ASSERT_TRUE(ql && qr);
  const auto on = sg::stairs::epipolar_curve_distance_px(rig, *ql, *qr, 1.5, 4.0);
  ASSERT_TRUE(on);
  EXPECT_LT(*on, 0.01);
  const auto off =
      sg::stairs::epipolar_curve_distance_px(rig, *ql, *qr + Eigen::Vector2d(0, 3), 1.5, 4.0);
  ASSERT_TRUE(off);
  EXPECT_NEAR(*off, 3.0, 0.1);  // a near side-by-side rig: the curve runs along the rows
  EXPECT_FALSE(sg::stairs::epipolar_curve_distance_px(rig, *ql, *qr, 0.0, 4.0));
}
