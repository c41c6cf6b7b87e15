// Paper B Eq. 2 (METHODS B1): linearised, rsd is proportional to the relative depth Z_t − Z_f, so
// its sign tells which point is nearer. Checked numerically over the workspace: on a grid of rigs
// (baselines, focal lengths, target depths, parallel and verging cameras, the head's default
// mounting errors and lens distortion), rsd of Eq. 1 as written (per_point) and with the unity
// ratio is strictly monotonic in Z_t − Z_f for reference points around the target.
#include <gtest/gtest.h>

#include <cmath>

#include "stereoguide/handeye/relative_disparity.hpp"
#include "stereoguide/sim/active_head.hpp"

using namespace stereoguide;
using namespace stereoguide::handeye;
using robot::HeadCamera;

namespace {

struct Rig {
  double baseline_m, focal_mm, depth_m;
  bool verging;
};

// rsd for F = T + lateral + dz along the head's forward axis (x), T at `target`.
std::optional<double> rsd_at(const sim::ActiveHead& head, const Eigen::Vector3d& target,
                             const Eigen::Vector3d& reference, RatioMode ratio) {
  const auto tl = head.project(HeadCamera::left, target),
             tr = head.project(HeadCamera::right, target);
  const auto fl = head.project(HeadCamera::left, reference),
             fr = head.project(HeadCamera::right, reference);
  if (!tl || !tr || !fl || !fr) return std::nullopt;
  const robot::SensorSpec s = head.sensor();
  const Eigen::Vector2d c(s.centre_u_px(), s.centre_v_px());
  RsdOptions o;
  o.ratio = ratio;
  const auto r = relative_stereo_disparity({*tl, *tr}, {*fl, *fr}, {}, {c, c}, o);
  return r.value;
}

}  // namespace

TEST(RelativeDisparity, MonotonicInRelativeDepthOverRigsAndWorkspace) {
  int curves = 0;
  for (double baseline : {0.12, 0.5, 0.94, 1.5}) {
    for (double focal : {25.0, 45.0}) {
      for (double depth : {1.0, 2.05, 3.0}) {
        for (bool verging : {false, true}) {
          sim::ActiveHeadConfig hc;
          hc.baseline_m = baseline;
          hc.initial_focal_mm = focal;
          sim::ActiveHead head(hc, [] { return sim::Scene{}; });
          // Verging: both cameras fixate a point at the target depth; parallel: a point 1 km ahead.
          const Eigen::Vector3d fixation(verging ? depth : 1000.0, 0, 0);
          for (HeadCamera cam : {HeadCamera::left, HeadCamera::right})
            head.set_pan_tilt(cam, head.pan_tilt_toward(cam, fixation));
          // Targets off the fixation row (|v| above Eq. 1's ill-conditioned band of 20 px with
          // the right camera's tilt error), inside the 45 mm view; reference points around them.
          for (double ty : {-0.03, 0.02}) {
            for (double tz : {-0.035, 0.035}) {
              const Eigen::Vector3d target(depth, ty * depth, tz * depth);
              for (double dy : {-0.01, 0.0, 0.01}) {
                for (double dzv : {-0.01, 0.0, 0.01}) {
                  for (RatioMode ratio : {RatioMode::per_point, RatioMode::unity}) {
                    // Z_t − Z_f from −50 to +50 mm (F from behind the target to in front of it).
                    std::vector<double> rsd;
                    for (int k = -10; k <= 10; ++k) {
                      const double rel_depth = 0.005 * k;
                      const Eigen::Vector3d reference =
                          target + Eigen::Vector3d(-rel_depth, dy, dzv);
                      const auto r = rsd_at(head, target, reference, ratio);
                      ASSERT_TRUE(r) << "baseline " << baseline << " focal " << focal << " depth "
                                     << depth << (verging ? " verging" : " parallel") << " target "
                                     << target.transpose() << " rel " << rel_depth;
                      rsd.push_back(*r);
                    }
                    for (std::size_t i = 1; i < rsd.size(); ++i)
                      ASSERT_LT(rsd[i], rsd[i - 1])
                          << "baseline " << baseline << " focal " << focal << " depth " << depth
                          << (verging ? " verging" : " parallel") << " step " << i;
                    // One sign everywhere: the nearer F (larger disparity), the smaller rsd.
                    EXPECT_LT(rsd.back(), rsd.front());
                    ++curves;
                  }
                }
              }
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(curves, 4 * 2 * 3 * 2 * 4 * 9 * 2);
}

// On the line of sight through T the rsd is zero only at T itself: coincidence, not just equal
// image positions in one camera.
TEST(RelativeDisparity, ZeroOnlyAtEqualDepthAlongTheDepthAxis) {
  sim::ActiveHeadConfig hc;
  sim::ActiveHead head(hc, [] { return sim::Scene{}; });
  const Eigen::Vector3d target(2.05, 0.03, 0.05);
  for (HeadCamera cam : {HeadCamera::left, HeadCamera::right})
    head.set_pan_tilt(cam, head.pan_tilt_toward(cam, Eigen::Vector3d(2.05, 0, 0)));
  EXPECT_NEAR(*rsd_at(head, target, target, RatioMode::per_point), 0.0, 1e-9);
  for (double rel : {-0.02, -0.002, 0.002, 0.02})
    EXPECT_GT(
        std::abs(*rsd_at(head, target, target - Eigen::Vector3d(rel, 0, 0), RatioMode::per_point)),
        0.1 * std::abs(rel) / 0.002)
        << rel;
}
