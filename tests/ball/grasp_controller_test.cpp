// ball::GraspController on the simulated neck and arm: search and re-acquisition when the ball is
// lost (the head turns to the last predicted position, then to the table's centre). The grasp
// statistics themselves: tests/experiments/grasp_experiment_test.cpp.
#include "stereoguide/ball/grasp_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "stereoguide/core/error.hpp"
#include "stereoguide/sim/grasping_arm.hpp"
#include "stereoguide/sim/neck_head.hpp"

namespace stereoguide::ball {
namespace {

// Distance of p from the left camera's optical axis.
double off_axis_m(const sim::NeckHead& head, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = head.T_base_left(head.joint_angles()).inverse() * p;
  return std::hypot(q.x(), q.y());
}

TEST(GraspController, LostBallIsSearchedAtItsPredictedPositionThenOverTheTable) {
  sim::NeckHeadConfig hc;
  const Eigen::Vector3d start(0.6, -0.2, 0.74), v(0.0, 0.2, 0.0);
  hc.start = robot::aim_left_camera_at(sim::NeckHead(hc), start, {});
  sim::NeckHead head(hc);
  EXPECT_LT(off_axis_m(head, start), 1e-6);
  sim::GraspingArm arm(sim::GraspingArmConfig{}, Eigen::Vector3d(0.35, -0.3, 0.95));
  GraspControllerOptions o;
  o.ball_region =
      GraspControllerOptions::Region{Eigen::Vector2d(0.35, -0.45), Eigen::Vector2d(0.95, 0.45)};
  o.close_tolerance_m = 1e-6;  // this test is about the head: no grasp while the ball moves
  GraspController controller(head, arm, o);
  const double dt = 1.0 / 30, latency = 0.02;
  double t = 0;
  std::optional<Eigen::Vector3d> seen_at;  // the ball where it reappears (static)
  auto frame = [&](bool visible) {
    BallSighting s;
    s.capture_time_s = t;
    s.joints_at_capture = head.joint_angles();
    if (visible)
      s.p_left = head.T_base_left(s.joints_at_capture).inverse() * seen_at.value_or(start + t * v);
    head.advance(latency);
    arm.advance(latency);
    const GraspControlStep step = controller.update(s, t + latency);
    head.advance(dt - latency);
    arm.advance(dt - latency);
    t += dt;
    return step;
  };
  // 1 s of tracking: the head follows the ball.
  while (t < 1.0) frame(true);
  EXPECT_EQ(controller.phase(), GraspPhase::tracking);
  EXPECT_LT(off_axis_m(head, start + t * v), 0.01);
  const double t_lost = t;
  // The ball vanishes (occluded): the track coasts for lost_timeout_s, then the search starts at
  // where the ball should be by then (it kept rolling at 0.2 m/s along y).
  while (t < t_lost + o.lost_timeout_s + 0.3) frame(false);
  EXPECT_EQ(controller.phase(), GraspPhase::searching);
  EXPECT_FALSE(controller.filter().initialised());
  const Eigen::Vector3d expected =
      start + (t_lost + o.lost_timeout_s + latency + o.search_lead_s) * v;
  EXPECT_LT(off_axis_m(head, expected), 0.03);
  // Still nothing: the head turns to the table's centre (most of the table in view).
  while (t < t_lost + o.lost_timeout_s + o.search_last_position_s + 1.0) frame(false);
  EXPECT_LT(off_axis_m(head, Eigen::Vector3d(0.65, 0.0, 0.74)), 0.01);
  // The ball is seen again (it stopped elsewhere): tracking resumes from the new fix and the
  // head centres it.
  seen_at = Eigen::Vector3d(0.8, 0.15, 0.74);
  for (int k = 0; k < 20; ++k) frame(true);
  EXPECT_NE(controller.phase(),
            GraspPhase::searching);  // tracking (or already closing on the still ball)
  EXPECT_TRUE(controller.filter().initialised());
  EXPECT_LT(off_axis_m(head, *seen_at), 0.01);
}

// Riding along a ball that rolls straight at 0.5 m/s (exact measurements, 30 Hz, 20 ms
// processing, the simulated arm's 50 ms latency): the hand waits on the ball's path, starts
// ahead of it and lets it catch up — it never moves against the ball once near it (the earliest
// intercept re-chosen every frame slid toward the oncoming ball: a head-on meeting) — and then
// rides along without lag (targets held for a frame without the hold lead: ≈ 12 mm behind).
TEST(GraspController, HandMeetsAStraightRollingBallMovingWithItAndRidesAlongWithoutLag) {
  sim::NeckHeadConfig hc;
  const Eigen::Vector3d start(0.45, -0.35, 0.74), v(0.1, 0.49, 0.0);  // |v| = 0.5 m/s
  hc.start = robot::aim_left_camera_at(sim::NeckHead(hc), start, {});
  sim::NeckHead head(hc);
  sim::GraspingArm arm(sim::GraspingArmConfig{}, Eigen::Vector3d(0.75, 0.1, 0.95));
  GraspControllerOptions o;
  o.close_tolerance_m = 1e-9;  // never close: this test watches the approach and the ride
  GraspController controller(head, arm, o);
  const Eigen::Vector3d u = v.normalized();
  const double dt = 1.0 / 30, latency = 0.02, h = 1e-3;
  double t = 0, min_along_near_mps = 1, max_relative_touching_mps = 0, lag_sum_m = 0;
  int lag_n = 0;
  bool touched = false;
  auto advance = [&](double span, double t0) {  // 1 ms steps: the hand sampled finely near the ball
    for (int k = 1; k <= static_cast<int>(std::lround(span / h)); ++k) {
      head.advance(h);
      arm.advance(h);
      const double tk = t0 + k * h;
      const Eigen::Vector3d ball = start + tk * v, hand = arm.reported_position();
      const double d = (hand - ball).norm();
      if (d < 0.05) min_along_near_mps = std::min(min_along_near_mps, arm.velocity_mps().dot(u));
      if (d < 0.005) {
        touched = true;
        max_relative_touching_mps =
            std::max(max_relative_touching_mps, (arm.velocity_mps() - v).norm());
      }
      if (tk > 1.1) {
        lag_sum_m += (hand - ball).dot(u);
        ++lag_n;
      }
    }
  };
  while (t < 1.5) {
    BallSighting s;
    s.capture_time_s = t;
    s.joints_at_capture = head.joint_angles();
    s.p_left = head.T_base_left(s.joints_at_capture).inverse() * (start + t * v);
    advance(latency, t);
    controller.update(s, t + latency);
    advance(dt - latency, t + latency);
    t += dt;
  }
  std::printf(
      "[grasp controller] near the ball: hand speed along the ball's path ≥ %.2f m/s, relative "
      "speed "
      "within 5 mm ≤ %.2f m/s, mean lag %.1f mm\n",
      min_along_near_mps, max_relative_touching_mps, 1e3 * lag_sum_m / std::max(1, lag_n));
  EXPECT_GT(min_along_near_mps, -0.02);  // measured 0.00 (waiting); head-on ≈ −0.2 or worse
  ASSERT_TRUE(touched);
  EXPECT_LT(max_relative_touching_mps, 0.15);  // measured 0.11
  ASSERT_GT(lag_n, 0);
  EXPECT_LT(std::abs(lag_sum_m / lag_n), 0.003);  // measured ≈ 0.3 mm
}

// Options from outside (the Python binding's keywords) are checked, each bad one named.
TEST(GraspController, ValidateOptionsNamesTheBadOption) {
  auto where = [](const GraspControllerOptions& o) -> std::string {
    try {
      validate_grasp_options(o, "grasp");
    } catch (const Error& e) {
      return e.where();
    }
    return "valid";
  };
  EXPECT_EQ(where({}), "valid");
  GraspControllerOptions o;
  o.close_tolerance_m = 0;
  EXPECT_EQ(where(o), "grasp:close_tolerance_m");
  o = {};
  o.head_gain_per_s = std::nan("");
  EXPECT_EQ(where(o), "grasp:head_gain_per_s");
  o = {};
  o.ball_region = GraspControllerOptions::Region{Eigen::Vector2d(1, 0), Eigen::Vector2d(0.5, 1)};
  EXPECT_EQ(where(o), "grasp:ball_region");
}

}  // namespace
}  // namespace stereoguide::ball
