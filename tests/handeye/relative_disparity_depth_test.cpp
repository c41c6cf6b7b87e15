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

// Why Eq. 1's literal ratio v_l / v_r fails near the centre row (METHODS B1): the ratio should be
// the two cameras' relative magnification (f_l / Z_l) / (f_r / Z_r), but any vertical
// misalignment Δv between the images (the simulator's default head: the right camera's 0.3° tilt
// difference alone is 20 px at 45 mm) makes v_l / v_r off by about Δv / v_r, and rsd by
// u_r Δv / v_r. Measured here at 45 mm on a head verging at 2.05 m, points 120 px right of the
// centre: rsd error 11.9 px at |v_r| = 200 px, 23.7 at 100, 118 at 20, 471 at 5 — and it differs
// between F and T whenever their rows differ, so e(w) is neither linear nor well-defined near
// |v_r| ≈ 0, which fixation makes the rule.
TEST(RelativeDisparity, LiteralRatioErrorGrowsAsOneOverVNearTheCentreRow) {
  sim::ActiveHeadConfig hc;
  hc.initial_focal_mm = 45;
  sim::ActiveHead head(hc, [] { return sim::Scene{}; });
  const Eigen::Vector3d fixation(2.05, 0, 0);
  for (HeadCamera cam : {HeadCamera::left, HeadCamera::right})
    head.set_pan_tilt(cam, head.pan_tilt_toward(cam, fixation));
  const robot::SensorSpec s = head.sensor();
  const Eigen::Vector2d c(s.centre_u_px(), s.centre_v_px());
  const double px_per_m = head.camera(HeadCamera::right).fx / 2.05;
  std::vector<std::pair<double, double>> v_and_error;  // (|v_r| px, rsd error px)
  for (double v_target_px : {200.0, 100.0, 50.0, 20.0, 10.0, 5.0}) {
    // Find the height at which the point's right-image v is v_target_px (bisection on z).
    double lo = -0.2, hi = 0.2;
    const auto v_right = [&](double z) {
      return head.project(HeadCamera::right, Eigen::Vector3d(2.05, -120.0 / px_per_m, z))->y() -
             c.y();
    };
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((v_right(mid) > v_target_px) == (v_right(lo) > v_target_px) ? lo : hi) = mid;
    }
    const Eigen::Vector3d p(2.05, -120.0 / px_per_m, 0.5 * (lo + hi));
    const Eigen::Vector2d ql = *head.project(HeadCamera::left, p) - c;
    const Eigen::Vector2d qr = *head.project(HeadCamera::right, p) - c;
    const double z_l = (head.T_world_camera(HeadCamera::left).inverse() * p).z();
    const double z_r = (head.T_world_camera(HeadCamera::right).inverse() * p).z();
    const double s_true =
        (head.camera(HeadCamera::left).fy / z_l) / (head.camera(HeadCamera::right).fy / z_r);
    const double s_literal = ql.y() / qr.y();
    v_and_error.push_back({std::abs(qr.y()), std::abs((s_literal - s_true) * qr.x())});
  }
  for (std::size_t i = 1; i < v_and_error.size(); ++i)
    EXPECT_GT(v_and_error[i].second, v_and_error[i - 1].second) << v_and_error[i].first;
  // ∝ 1 / |v_r|: from 200 px to 10 px the error grows about twenty-fold.
  EXPECT_GT(v_and_error[4].second / v_and_error[0].second, 10.0);
  EXPECT_GT(v_and_error[3].second, 50.0);  // at |v_r| = 20 px (the refused band's edge)
  for (const auto& [v, err] : v_and_error)
    std::printf("|v_r| %.0f px: rsd error %.2f px\n", v, err);
}
