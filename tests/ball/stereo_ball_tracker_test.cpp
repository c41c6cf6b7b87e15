// The stereo ball tracker on rendered sequences against the simulator's truth (issue 5 targets):
// 640×480, 10 cm baseline, noise σ = 2 grey levels, blur 0.5 px, 3×3 supersampling; the crude
// OpenCV baseline (crude_baseline.hpp) is measured on the same frames. Numbers:
// docs/results/ball.md.
#include "stereoguide/ball/stereo_ball_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

#include "ball_scene.hpp"
#include "stereoguide/ball/crude_baseline.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::ball::testing {
namespace {

constexpr double kDt = 1.0 / 30;

struct SequenceStats {
  int frames = 0, found = 0, crude_found = 0;
  double ss = 0, ss_crude = 0, max_err = 0;
  double rms_mm() const { return 1e3 * std::sqrt(ss / std::max(found, 1)); }
  double crude_rms_mm() const { return 1e3 * std::sqrt(ss_crude / std::max(crude_found, 1)); }
};

// Tracks a ball along `path` (world positions, one per frame) and compares with the truth.
// fresh_each_frame: a new tracker per frame (positions far apart: per-frame accuracy only).
SequenceStats run_sequence(const std::vector<Eigen::Vector3d>& path, std::uint64_t seed,
                           bool fresh_each_frame = false, const BallTrackerOptions& options = {}) {
  const StereoRig rig = ball_test_rig();
  const Eigen::Isometry3d T = ball_test_pose();
  StereoBallTracker tracker(rig, options);
  SequenceStats s;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const auto img =
        render_around_spheres(ball_scene(path[k]), rig, T, ball_render_options(seed + 2 * k));
    const Eigen::Vector3d truth = T.inverse() * path[k];
    if (fresh_each_frame) tracker.reset();
    const BallFrame f = tracker.process(img.left, img.right, kDt * static_cast<double>(k));
    ++s.frames;
    if (f.found()) {
      const double e = (f.measurement->sphere.center_left - truth).norm();
      s.ss += e * e;
      s.max_err = std::max(s.max_err, e);
      ++s.found;
      EXPECT_TRUE(f.filtered_position_left && f.velocity_left_mps);
    } else {
      EXPECT_FALSE(f.filtered_position_left);
    }
    if (const auto crude = crude_ball_baseline(rig, img.left, img.right)) {
      s.ss_crude += (crude->p_left - truth).squaredNorm();
      ++s.crude_found;
    }
  }
  return s;
}

TEST(StereoBallTracker, SequenceAt2mMeetsTheAccuracyTargetAndBeatsTheCrudeBaseline) {
  // 24 frames at 30 Hz, 1.8–2.2 m, sweeping the image from az −0.3 to +0.3 rad (≈ 0.6 m/s).
  std::vector<Eigen::Vector3d> path;
  for (int k = 0; k < 24; ++k)
    path.push_back(
        ball_in_view(2.0 + 0.2 * std::sin(k / 5.0), -0.3 + 0.026 * k, 0.15 * std::sin(k / 4.0)));
  const SequenceStats s = run_sequence(path, 11);
  std::printf(
      "[ball] 2 m: found %d/%d, RMS %.2f mm (max %.2f mm); crude baseline RMS %.2f mm (%d/%d)\n",
      s.found, s.frames, s.rms_mm(), 1e3 * s.max_err, s.crude_rms_mm(), s.crude_found, s.frames);
  EXPECT_GE(s.found, static_cast<int>(std::ceil(0.98 * s.frames)));
  EXPECT_LE(s.rms_mm(), 3.0);
  EXPECT_LT(s.rms_mm(), s.crude_rms_mm());
}

TEST(StereoBallTracker, HueHistogramLearntFromTheFirstFixTracksAsWellAsTheHsvBox) {
  // The same kind of 2 m sequence (12 frames); the histogram replaces the HSV box after frame 0.
  std::vector<Eigen::Vector3d> path;
  for (int k = 0; k < 12; ++k)
    path.push_back(ball_in_view(2.0, -0.15 + 0.026 * k, 0.1 * std::sin(k / 4.0)));
  BallTrackerOptions options;
  options.learn_hue_histogram_bins = 30;
  const StereoRig rig = ball_test_rig();
  const SequenceStats s = run_sequence(path, 71, false, options);
  std::printf("[ball] 2 m, hue histogram: found %d/%d, RMS %.2f mm\n", s.found, s.frames,
              s.rms_mm());
  EXPECT_EQ(s.found, s.frames);
  EXPECT_LE(s.rms_mm(), 3.0);
  // And the model really switched.
  StereoBallTracker tracker(rig, options);
  const auto img =
      render_around_spheres(ball_scene(path[0]), rig, ball_test_pose(), ball_render_options(5));
  ASSERT_TRUE(tracker.process(img.left, img.right, 0).found());
  EXPECT_EQ(tracker.color_model().kind(), ColorModelKind::hue_histogram);
}

TEST(StereoBallTracker, AccuracyAt1mAnd3m) {
  for (double d : {1.0, 3.0}) {
    std::vector<Eigen::Vector3d> path;
    for (int k = 0; k < 6; ++k)
      path.push_back(ball_in_view(d, -0.25 + 0.1 * k, (d < 2 ? 0.2 : -0.1) - 0.05 * k));
    const SequenceStats s = run_sequence(path, 40 + static_cast<int>(d), true);
    std::printf("[ball] %.0f m: found %d/%d, RMS %.2f mm; crude baseline RMS %.2f mm\n", d, s.found,
                s.frames, s.rms_mm(), s.crude_rms_mm());
    EXPECT_EQ(s.found, s.frames);
    // Stereo depth error grows as Z²: stated bounds 1 mm at 1 m, 7 mm at 3 m.
    EXPECT_LE(s.rms_mm(), d < 2 ? 1.0 : 7.0);
  }
}

TEST(StereoBallTracker, NoTrackOnFramesWithoutABall) {
  const StereoRig rig = ball_test_rig();
  const Eigen::Isometry3d T = ball_test_pose();
  StereoBallTracker tracker(rig);
  // A track first…
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d p = ball_in_view(2.0, 0.01 * k, 0.0);
    const auto img = render_around_spheres(ball_scene(p), rig, T, ball_render_options(k));
    ASSERT_TRUE(tracker.process(img.left, img.right, kDt * k).found());
  }
  // …then the ball is gone: a full view of floor, wall and a grey box, no red.
  sim::Scene empty = ball_scene(Eigen::Vector3d::Zero());
  empty.spheres.clear();
  sim::Box box;
  box.T_world_box.translation() = Eigen::Vector3d(2.5, 0.3, 0.15);
  empty.boxes.push_back(box);
  auto options = ball_render_options(99);
  options.supersample = 1;
  const auto img = sim::render_stereo(empty, rig, T, options);
  const int coast = BallTrackerOptions{}.max_coast_frames;
  for (int k = 3; k < 3 + coast + 3; ++k) {
    const BallFrame f = tracker.process(img.left, img.right, kDt * k);
    EXPECT_FALSE(f.found());
    EXPECT_FALSE(f.measurement);
    EXPECT_FALSE(f.filtered_position_left);
    EXPECT_EQ(f.predicted_position_left.has_value(), k - 3 < coast)
        << k;  // coasts, then drops the track
  }
  EXPECT_FALSE(tracker.tracking());
  StereoBallTracker fresh(rig);
  EXPECT_FALSE(fresh.process(img.left, img.right, 0).found());
}

// A pair that does not fit the rig (the left image shifted by whole rows: a cropped or re-timed
// capture) is never a confident ball: the right image is searched only inside the epipolar band of
// the left centre, so a shift past the band is no stereo match — never a position.
TEST(StereoBallTracker, ALeftImageShiftedByRowsIsNoStereoMatchNotAPosition) {
  const StereoRig rig = ball_test_rig();
  const Eigen::Isometry3d T = ball_test_pose();
  const auto img = render_around_spheres(ball_scene(ball_in_view(2.0, 0.0, 0.0)), rig, T,
                                         ball_render_options(3));
  ASSERT_TRUE(StereoBallTracker(rig).process(img.left, img.right, 0).found());
  for (const int rows : {8, 20, 40}) {
    cv::Mat shifted;
    const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, 0, 0, 1, rows);
    cv::warpAffine(img.left, shifted, M, img.left.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    const BallFrame f = StereoBallTracker(rig).process(shifted, img.right, 0);
    EXPECT_EQ(f.status, BallStatus::no_stereo_match) << rows << ": " << to_string(f.status);
    EXPECT_FALSE(f.measurement) << rows;
  }
}

TEST(StereoBallTracker, SecondRedObjectIsGated) {
  const StereoRig rig = ball_test_rig();
  const Eigen::Isometry3d T = ball_test_pose();
  StereoBallTracker tracker(rig);
  // Distractors: a second red ball of the same size 0.6 m farther and to the side, and a red box.
  sim::Sphere other;
  other.radius_m = 0.05;
  other.center_world = ball_in_view(2.6, 0.25, -0.05);
  sim::Box red_box;
  red_box.size_m = Eigen::Vector3d(0.12, 0.12, 0.12);
  red_box.T_world_box.translation() = ball_in_view(1.8, -0.3, 0.05);
  red_box.material.albedo_rgb = Eigen::Vector3d(0.8, 0.08, 0.06);
  int k = 0;
  for (; k < 6; ++k) {
    const Eigen::Vector3d p = ball_in_view(2.0, -0.05 + 0.02 * k, 0.05);
    sim::Scene scene = ball_scene(p);
    scene.spheres.push_back(other);
    scene.boxes.push_back(red_box);
    const auto img = render_around_spheres(scene, rig, T, ball_render_options(200 + k));
    const BallFrame f = tracker.process(img.left, img.right, kDt * k);
    ASSERT_TRUE(f.found()) << k << " " << to_string(f.status);
    EXPECT_LT((f.measurement->sphere.center_left - T.inverse() * p).norm(), 0.005) << k;
  }
  // The ball disappears; the other red ball stays in view: no jump to it while the track lives.
  for (; k < 9; ++k) {
    sim::Scene scene = ball_scene(Eigen::Vector3d::Zero());
    scene.spheres = {other};
    scene.boxes.push_back(red_box);
    const auto img = render_around_spheres(scene, rig, T, ball_render_options(200 + k));
    const BallFrame f = tracker.process(img.left, img.right, kDt * k);
    EXPECT_FALSE(f.found()) << k;
    EXPECT_EQ(f.status, BallStatus::rejected_gate) << to_string(f.status);
  }
}

TEST(StereoBallTracker, BallPartlyOutOfView) {
  const StereoRig rig = ball_test_rig();
  const Eigen::Isometry3d T = ball_test_pose();
  // Centre 0.6 radius inside the left image's right border: about a third of the disc is cut off
  // (the right camera sees it whole, shifted by the disparity).
  const double d = 1.5, r_px = rig.left.fx * 0.05 / d;
  const double u = rig.left.width - 0.5 - 0.6 * r_px;
  const double az = std::atan((u - rig.left.cx) / rig.left.fx);
  const Eigen::Vector3d p = ball_in_view(d, az, 0.0);
  const auto img = render_around_spheres(ball_scene(p), rig, T, ball_render_options(300));
  StereoBallTracker tracker(rig);
  const BallFrame f = tracker.process(img.left, img.right, 0);
  ASSERT_TRUE(f.found()) << to_string(f.status);
  {  // found from the visible arc: then it must be right
    EXPECT_LT((f.measurement->sphere.center_left - T.inverse() * p).norm(), 0.01);
    EXPECT_NEAR(f.measurement->sphere.radius_m, 0.05, 0.005);
    EXPECT_TRUE(f.measurement->left.touches_border);
  }
  std::printf("[ball] partly out of view: %s\n", to_string(f.status));
}

// Black-box finding: two red balls on the same image row (same height) — the farther, larger-
// looking one's epipolar band holds the nearer one's right image, which came first; its sphere
// fit failed and the ball was never found (rejected_shape) while either ball alone was.
TEST(StereoBallTracker, ASecondBallOnTheSameEpipolarBandDoesNotHideTheFirst) {
  const StereoRig rig = ball_test_rig();
  const Eigen::Isometry3d T = ball_test_pose();
  int found = 0;
  for (const double el : {0.0, 0.05, 0.1}) {
    const Eigen::Vector3d big = ball_in_view(2.0, 0.17, el), near = ball_in_view(1.5, 0.02, el);
    sim::Scene scene = ball_scene(big, 0.08);  // 24 px, the largest blob: tried first
    sim::Sphere other;
    other.center_world = near;
    other.radius_m = 0.05;  // 20 px, inside the big one's band in the right image
    scene.spheres.push_back(other);
    const auto img = render_around_spheres(scene, rig, T, ball_render_options(400));
    StereoBallTracker tracker(rig);
    const BallFrame f = tracker.process(img.left, img.right, 0);
    ASSERT_TRUE(f.found()) << el << " " << to_string(f.status);
    if ((f.measurement->sphere.center_left - T.inverse() * big).norm() < 0.005) ++found;
    EXPECT_NEAR(f.measurement->sphere.radius_m, 0.08, 0.003) << "the largest ball, el = " << el;
  }
  EXPECT_EQ(found, 3);
}

// Input from outside (the Python binding) is checked, not asserted: each bad frame or option is an
// Error naming the argument; a good one passes; reset() lets a new sequence start at t = 0.
TEST(StereoBallTracker, CheckFrameAndOptionsNameTheBadArgument) {
  const StereoRig rig = ball_test_rig();
  StereoBallTracker tracker(rig);
  const cv::Mat good(rig.image_size(), CV_8UC3, cv::Scalar::all(0));
  const cv::Mat small(rig.image_size() / 2, CV_8UC3), grey(rig.image_size(), CV_8UC1);
  auto where = [&](const cv::Mat& l, const cv::Mat& r, double t) -> std::string {
    try {
      tracker.check_frame(l, r, t, "update");
    } catch (const Error& e) {
      return e.where();
    }
    return "passed";
  };
  EXPECT_EQ(where(good, good, 0.0), "passed");
  EXPECT_EQ(where(small, good, 0.0), "update:left");
  EXPECT_EQ(where(good, grey, 0.0), "update:right");
  EXPECT_EQ(where(good, good, std::nan("")), "update:t");
  tracker.process(good, good, 1.0);
  EXPECT_EQ(where(good, good, 1.0), "update:t");
  EXPECT_EQ(where(good, good, 1.1), "passed");
  tracker.reset();
  EXPECT_EQ(where(good, good, 0.0), "passed");

  BallTrackerOptions o;
  EXPECT_NO_THROW(validate_tracker_options(o, "opts"));
  o.max_depth_m = o.min_depth_m;
  EXPECT_THROW(validate_tracker_options(o, "opts"), Error);
  o = {};
  o.max_coast_frames = -1;
  EXPECT_THROW(validate_tracker_options(o, "opts"), Error);
}

}  // namespace
}  // namespace stereoguide::ball::testing
