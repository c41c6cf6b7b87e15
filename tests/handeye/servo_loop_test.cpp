// Servo loop (METHODS B2–B3) on a linear stand-in world: stopping rules and faults.
#include "stereoguide/handeye/servo_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "stereoguide/core/error.hpp"
#include "stereoguide/sim/active_head.hpp"
#include "stereoguide/sim/cartesian_arm.hpp"

using namespace stereoguide;
using namespace stereoguide::handeye;

namespace {
// Two affine "cameras" q = c + K p (px; p in metres); F follows the arm, T is fixed.
class LinearWorld final : public StereoCornerSource {
 public:
  LinearWorld(const sim::CartesianArm& arm, Eigen::Vector3d T, Eigen::Matrix<double, 2, 3> Kl,
              Eigen::Matrix<double, 2, 3> Kr)
      : arm_(arm), T_(std::move(T)), Kl_(Kl), Kr_(Kr) {}
  MeasurementOutcome measure(PointSet) override {
    ++calls;
    MeasurementOutcome o;
    if (head && zoom_at_call && calls == *zoom_at_call)
      head->set_focal_mm(zoom_to_mm);  // an operator zooms
    if (lose_calls.count(calls)) {
      o.failure = MeasurementFailure::lost_in_left;
      o.detail = to_string(*o.failure);
      return o;
    }
    if (lose_after && calls > *lose_after) {
      if (!lost_at) lost_at = arm_.commanded_position();
      o.failure = MeasurementFailure::lost_in_right;
      o.detail = to_string(*o.failure);
      return o;
    }
    StereoMeasurement m;
    const Eigen::Vector2d c(383.5, 287.5);
    // Image scale follows the zoom (about the image centre) when a head is attached.
    const double k = head ? head->focal_mm() / 25.0 : 1.0;
    auto pix = [&](const Eigen::Vector3d& p) {
      return StereoPixel{c + k * Kl_ * p, c + k * Kr_ * p};
    };
    m.reference = pix(arm_.true_position());
    m.target = pix(T_);
    o.value = m;
    return o;
  }
  int calls = 0;
  std::optional<int> lose_after;
  std::set<int> lose_calls;  // transient loss: these calls fail (in the left image)
  robot::ActiveStereoHead* head = nullptr;
  std::optional<int> zoom_at_call;
  double zoom_to_mm = 35;
  std::optional<Eigen::Vector3d> lost_at;

 private:
  const sim::CartesianArm& arm_;
  Eigen::Vector3d T_;
  Eigen::Matrix<double, 2, 3> Kl_, Kr_;
};

struct Rig {
  sim::CartesianArm arm;
  sim::ActiveHead head;
  Eigen::Matrix<double, 2, 3> Kl, Kr;
  explicit Rig(const Eigen::Vector3d& start, robot::ArmWorkspace ws = {})
      : arm(make_arm(start, ws)), head(sim::ActiveHeadConfig{}, [] { return sim::Scene{}; }) {
    Kl << 200, -2000, 30, 10, 40, -2000;
    Kr << 900, -1800, 20, -12, 35, -2010;
  }
  static sim::CartesianArm make_arm(const Eigen::Vector3d& start, robot::ArmWorkspace ws) {
    sim::CartesianArmConfig c;
    c.repeatability_sigma_m = 0;
    c.workspace = ws;
    return sim::CartesianArm(c, start);
  }
};
}  // namespace

TEST(ServoLoop, ConvergesOntoTheTargetAndEndsWithTheOneShotMove) {
  const Eigen::Vector3d T(0.6, 0.02, 0.25);
  Rig rig(T + Eigen::Vector3d(0.08, -0.1, 0.12));
  LinearWorld world(rig.arm, T, rig.Kl, rig.Kr);
  const ServoResult r = ServoLoop(ServoConfig{}).run(rig.arm, rig.head, world);
  ASSERT_EQ(r.status, ServoStatus::converged) << r.reason;
  EXPECT_LT((rig.arm.true_position() - T).norm(), 1e-5);
  // The final move removes the vertical offset (about −h along z).
  EXPECT_NEAR(r.final_move_base_m.z(), -ServoConfig{}.vertical_offset_m, 1e-4);
}

TEST(ServoLoop, CornerLostStopsWithoutMovingAgain) {
  const Eigen::Vector3d T(0.6, 0.02, 0.25);
  Rig rig(T + Eigen::Vector3d(0.08, -0.1, 0.12));
  LinearWorld world(rig.arm, T, rig.Kl, rig.Kr);
  world.lose_after = 12;
  const ServoResult r = ServoLoop(ServoConfig{}).run(rig.arm, rig.head, world);
  EXPECT_EQ(r.status, ServoStatus::corner_lost);
  ASSERT_TRUE(world.lost_at);
  EXPECT_EQ(rig.arm.commanded_position(), *world.lost_at);
}

TEST(ServoLoop, TargetOutsideTheWorkspaceIsAClearStatus) {
  const Eigen::Vector3d T(0.6, 0.02, 0.25);
  robot::ArmWorkspace ws;
  ws.min_base_m = Eigen::Vector3d(0.62, -1, 0);  // the target lies outside (x < 0.62)
  ws.max_base_m = Eigen::Vector3d(1.0, 1, 1);
  Rig rig(T + Eigen::Vector3d(0.08, -0.1, 0.12), ws);
  LinearWorld world(rig.arm, T, rig.Kl, rig.Kr);
  const ServoResult r = ServoLoop(ServoConfig{}).run(rig.arm, rig.head, world);
  EXPECT_EQ(r.status, ServoStatus::outside_workspace) << r.reason;
  EXPECT_TRUE(ws.contains(rig.arm.true_position()));
}

TEST(ServoLoop, NearSingularMapRefusesToMove) {
  const Eigen::Vector3d T(0.6, 0.02, 0.25);
  Rig rig(T + Eigen::Vector3d(0.08, -0.1, 0.12));
  rig.Kr.row(0) = rig.Kl.row(0);  // no relative disparity: depth unobservable
  LinearWorld world(rig.arm, T, rig.Kl, rig.Kr);
  const Eigen::Vector3d start = rig.arm.true_position();
  const ServoResult r = ServoLoop(ServoConfig{}).run(rig.arm, rig.head, world);
  EXPECT_EQ(r.status, ServoStatus::map_singular) << r.reason;
  EXPECT_LT((rig.arm.true_position() - start).norm(), 1e-9);  // probes returned, no servo move
}

// Records every commanded move so tests can check that no move was wild.
class RecordingArm final : public robot::Arm {
 public:
  explicit RecordingArm(sim::CartesianArm& inner) : inner_(inner) {}
  std::optional<robot::ArmRefusal> move_to(const Eigen::Vector3d& p) override {
    max_move_m = std::max(max_move_m, (p - inner_.commanded_position()).norm());
    return inner_.move_to(p);
  }
  Eigen::Vector3d commanded_position() const override { return inner_.commanded_position(); }
  Eigen::Vector3d reported_position() const override { return inner_.reported_position(); }
  bool motion_done() const override { return inner_.motion_done(); }
  void advance(double dt) override { inner_.advance(dt); }
  void open_gripper() override { inner_.open_gripper(); }
  void close_gripper() override { inner_.close_gripper(); }
  robot::GripperState gripper() const override { return inner_.gripper(); }
  robot::ArmLimits limits() const override { return inner_.limits(); }
  robot::ArmWorkspace workspace() const override { return inner_.workspace(); }
  double max_move_m = 0;

 private:
  sim::CartesianArm& inner_;
};

TEST(ServoLoop, TransientCornerLossIsReacquiredWithoutMovingOnIt) {
  const Eigen::Vector3d T(0.6, 0.02, 0.25);
  Rig rig(T + Eigen::Vector3d(0.08, -0.1, 0.12));
  LinearWorld world(rig.arm, T, rig.Kl, rig.Kr);
  world.lose_calls = {14, 15};  // two failed measurements in a row, within reacquire_attempts
  RecordingArm arm(rig.arm);
  const ServoResult r = ServoLoop(ServoConfig{}).run(arm, rig.head, world);
  ASSERT_EQ(r.status, ServoStatus::converged) << r.reason;
  EXPECT_LT((rig.arm.true_position() - T).norm(), 1e-5);
  EXPECT_LE(arm.max_move_m, ServoConfig{}.max_step_m + 1e-9);
  // One more loss than the loop retries: it stops where it is.
  Rig rig2(T + Eigen::Vector3d(0.08, -0.1, 0.12));
  LinearWorld world2(rig2.arm, T, rig2.Kl, rig2.Kr);
  world2.lose_calls = {14, 15, 16};
  const ServoResult r2 = ServoLoop(ServoConfig{}).run(rig2.arm, rig2.head, world2);
  EXPECT_EQ(r2.status, ServoStatus::corner_lost);
  EXPECT_NE(r2.reason.find("left"), std::string::npos) << r2.reason;
}

TEST(ServoLoop, ZoomChangeMidApproachIsAbsorbedWithoutAWildMove) {
  const Eigen::Vector3d T(0.6, 0.02, 0.25);
  for (int zoom_call : {3, 8, 12, 20}) {  // during the probe, and at several points of the approach
    Rig rig(T + Eigen::Vector3d(0.08, -0.1, 0.12));
    LinearWorld world(rig.arm, T, rig.Kl, rig.Kr);
    world.head = &rig.head;
    world.zoom_at_call = zoom_call;
    world.zoom_to_mm = 40;
    RecordingArm arm(rig.arm);
    ServoConfig config;
    config.after_zoom = AfterZoom::reprobe;  // measurements enough for a zoom at call 20
    const ServoResult r = ServoLoop(config).run(arm, rig.head, world);
    ASSERT_EQ(r.status, ServoStatus::converged) << "zoom at call " << zoom_call << ": " << r.reason;
    EXPECT_EQ(r.unexpected_zoom_changes, 1) << zoom_call;
    EXPECT_LT((rig.arm.true_position() - T).norm(), 1e-5) << zoom_call;
    EXPECT_LE(arm.max_move_m, ServoConfig{}.max_step_m + 1e-9) << zoom_call;
  }
}

TEST(CartesianArm, RespectsSpeedLimitLatencyAndRepeatability) {
  sim::CartesianArmConfig c;
  c.limits = {0.2, 1.0, 0.05};
  c.repeatability_sigma_m = 50e-6;
  c.seed = 9;
  sim::CartesianArm arm(c, Eigen::Vector3d::Zero());
  ASSERT_FALSE(arm.move_to(Eigen::Vector3d(0.3, 0, 0)));
  arm.advance(0.04);
  EXPECT_LT(arm.reported_position().norm(), 1e-12);  // still in the latency window
  double vmax = 0;
  for (int i = 0; i < 300; ++i) {
    arm.advance(0.01);
    vmax = std::max(vmax, arm.velocity_mps().norm());
  }
  EXPECT_TRUE(arm.motion_done());
  EXPECT_LE(vmax, 0.2 + 1e-9);
  EXPECT_NEAR(arm.reported_position().x(), 0.3, 1e-12);
  EXPECT_LT((arm.true_position() - arm.reported_position()).norm(), 5 * 50e-6);
  EXPECT_GT((arm.true_position() - arm.reported_position()).norm(), 0.0);
  EXPECT_TRUE(arm.move_to(Eigen::Vector3d(5, 0, 0)).has_value());  // outside the workspace
}

// A configuration from outside (the Python binding's keywords) is checked field by field.
TEST(ServoLoop, ValidateConfigNamesTheBadField) {
  auto where = [](const ServoConfig& c) -> std::string {
    try {
      validate_servo_config(c, "ServoLoop");
    } catch (const Error& e) {
      return e.where();
    }
    return "valid";
  };
  EXPECT_EQ(where(ServoConfig{}), "valid");
  ServoConfig c;
  c.max_iterations = 0;
  EXPECT_EQ(where(c), "ServoLoop:max_iterations");
  c = {};
  c.fine_probe_m = -0.01;
  EXPECT_EQ(where(c), "ServoLoop:fine_probe_m");
  c = {};
  c.fine_tolerance_m = std::nan("");
  EXPECT_EQ(where(c), "ServoLoop:fine_tolerance_m");
  c = {};
  c.target_focal_mm = 0.0;
  EXPECT_EQ(where(c), "ServoLoop:target_focal_mm");
}
