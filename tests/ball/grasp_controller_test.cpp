// ball::GraspController on the simulated neck and arm: search and re-acquisition when the ball is
// lost (the head turns to the last predicted position, then to the table's centre). The grasp
// statistics themselves: tests/experiments/grasp_experiment_test.cpp.
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "stereoguide/ball/grasp_controller.hpp"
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
  o.ball_region = GraspControllerOptions::Region{Eigen::Vector2d(0.35, -0.45), Eigen::Vector2d(0.95, 0.45)};
  o.close_tolerance_m = 1e-6;  // this test is about the head: no grasp while the ball moves
  GraspController controller(head, arm, o);
  const double dt = 1.0 / 30, latency = 0.02;
  double t = 0;
  std::optional<Eigen::Vector3d> seen_at;  // the ball where it reappears (static)
  auto frame = [&](bool visible) {
    BallSighting s;
    s.capture_time_s = t;
    s.joints_at_capture = head.joint_angles();
    if (visible) s.p_left = head.T_base_left(s.joints_at_capture).inverse() * seen_at.value_or(start + t * v);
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
  const Eigen::Vector3d expected = start + (t_lost + o.lost_timeout_s + latency + o.search_lead_s) * v;
  EXPECT_LT(off_axis_m(head, expected), 0.03);
  // Still nothing: the head turns to the table's centre (most of the table in view).
  while (t < t_lost + o.lost_timeout_s + o.search_last_position_s + 1.0) frame(false);
  EXPECT_LT(off_axis_m(head, Eigen::Vector3d(0.65, 0.0, 0.74)), 0.01);
  // The ball is seen again (it stopped elsewhere): tracking resumes from the new fix and the
  // head centres it.
  seen_at = Eigen::Vector3d(0.8, 0.15, 0.74);
  for (int k = 0; k < 20; ++k) frame(true);
  EXPECT_NE(controller.phase(), GraspPhase::searching);  // tracking (or already closing on the still ball)
  EXPECT_TRUE(controller.filter().initialised());
  EXPECT_LT(off_axis_m(head, *seen_at), 0.01);
}

}  // namespace
}  // namespace stereoguide::ball
