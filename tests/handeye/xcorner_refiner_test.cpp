// The printed X-corner refiner (xcorner_refiner.hpp) against the simulator's ray-cast plates: a
// printed saddle is the same 3-D point in both views, whatever the plate's thickness and yaw.
#include "stereoguide/handeye/xcorner_refiner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/sim/active_head.hpp"

using namespace stereoguide;
using namespace stereoguide::handeye;

namespace {

struct RefinerErrors {
  double rms_px = 0, max_px = 0;
  int failures = 0;
};

// Two marked plates (3.3 mm thick, a floppy disk; yawed) at 2 m, both cameras, 25 and 45 mm;
// guesses off by up to `guess_px` in each axis. Errors against the true projection of the marks.
RefinerErrors measure(double guess_px, const XCornerRefineOptions& options, double square_m = 0.006,
                      double inset_m = 0.009) {
  sim::ActiveHeadConfig hc;
  hc.render.noise_sigma = 1.5;
  hc.render.blur_sigma_px = 0.6;
  sim::Scene scene;
  scene.floor.enabled = false;
  scene.background_rgb = {0.72, 0.72, 0.70};
  std::vector<Eigen::Vector3d> marks;
  for (int k = 0; k < 2; ++k) {
    sim::Plate plate;
    plate.thickness_m = 0.0033;
    const double yaw = (k == 0 ? 8.0 : -6.0) * kDeg;
    Eigen::Matrix3d facing;  // plate z toward the head (at the origin, looking +x), x to its right
    facing << 0, 0, -1, -1, 0, 0, 0, 1, 0;
    plate.T_world_plate.linear() =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * facing;
    plate.T_world_plate.translation() = Eigen::Vector3d(2.0, k == 0 ? 0.04 : -0.02, -0.06);
    const Eigen::Vector2d c =
        k == 0 ? Eigen::Vector2d(inset_m, inset_m)
               : Eigen::Vector2d(plate.width_m - inset_m, plate.height_m - inset_m);
    plate.marks.push_back({.center_m = c, .square_m = square_m});
    marks.push_back(plate.T_world_plate * Eigen::Vector3d(c.x(), c.y(), 0));
    scene.plates.push_back(plate);
  }
  sim::ActiveHead head(hc, [&] { return scene; });
  for (auto cam : {robot::HeadCamera::left, robot::HeadCamera::right})
    head.set_pan_tilt(cam, head.pan_tilt_toward(cam, Eigen::Vector3d(2.0, 0, 0)));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> off(-guess_px, guess_px);
  RefinerErrors out;
  double sum2 = 0;
  int n = 0;
  for (double focal : {25.0, 45.0}) {
    head.set_focal_mm(focal);
    for (int repeat = 0; repeat < 3; ++repeat) {
      for (const Eigen::Vector3d& m : marks) {
        for (auto cam : {robot::HeadCamera::left, robot::HeadCamera::right}) {
          const Eigen::Vector2d q = *head.project(cam, m);
          const Eigen::Vector2d guess = q + Eigen::Vector2d(off(rng), off(rng));
          const int half = options.search_radius_px > 8 ? 22 : 14;
          const cv::Rect rect(static_cast<int>(guess.x()) - half,
                              static_cast<int>(guess.y()) - half, 2 * half + 1, 2 * half + 1);
          const bool left = cam == robot::HeadCamera::left;
          const auto patches =
              head.capture_patches(left ? std::vector<cv::Rect>{rect} : std::vector<cv::Rect>{},
                                   left ? std::vector<cv::Rect>{} : std::vector<cv::Rect>{rect});
          const auto& p = left ? patches.left[0] : patches.right[0];
          const XCornerOutcome o = refine_xcorner(p.image, p.rect, guess, options);
          if (!o) {
            ++out.failures;
            continue;
          }
          const double err = (o.value->q_px - q).norm();
          out.max_px = std::max(out.max_px, err);
          sum2 += err * err;
          ++n;
        }
      }
    }
  }
  out.rms_px = n ? std::sqrt(sum2 / n) : 0;
  return out;
}

}  // namespace

// From guesses within ±2 px (the tracker's predictions): every mark found, with a third or less
// of the silhouette corner's 0.23–0.38 px error on 1 mm plates (docs/handeye.md), on 3.3 mm
// plates. Measured: rms 0.079 px, max 0.125 px; the error is a fixed function of the mark's
// sub-pixel position (repeated renders agree to 0.001 px), not image noise.
TEST(XCornerRefiner, RenderedMarkOnAThickYawedPlateMatchesTruth) {
  const RefinerErrors e = measure(2.0, {});
  EXPECT_EQ(e.failures, 0);
  EXPECT_LT(e.rms_px, 0.1);
  EXPECT_LT(e.max_px, 0.16);
}

// Re-acquisition after a jump: guesses up to ±8 px off, coarse saddle search first.
TEST(XCornerRefiner, SaddleSearchReacquiresFromAFarGuess) {
  XCornerRefineOptions o;
  o.search_radius_px = 16;
  const RefinerErrors e = measure(8.0, o);
  EXPECT_EQ(e.failures, 0);
  EXPECT_LT(e.rms_px, 0.1);
  EXPECT_LT(e.max_px, 0.16);
}

TEST(XCornerRefiner, FlatPatchHasNoCorner) {
  cv::Mat flat(29, 29, CV_8UC3, cv::Scalar(120, 120, 120));
  const XCornerOutcome o = refine_xcorner(flat, cv::Rect(100, 100, 29, 29), {114, 114});
  EXPECT_FALSE(o);
  ASSERT_TRUE(o.failure);
  EXPECT_EQ(*o.failure, XCornerFailure::low_contrast);
}
