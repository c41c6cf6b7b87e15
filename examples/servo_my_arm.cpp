// Drive the uncalibrated hand-eye servo loop (docs/handeye.md) with your own arm class.
// The loop only sees robot::Arm and robot::ActiveStereoHead; here the simulator's arm, head and
// corner positions stand in for a real arm driver, head and corner tracker.
#include <cstdio>
#include <stereoguide/handeye/servo_loop.hpp>
#include <stereoguide/sim/active_head.hpp>
#include <stereoguide/sim/cartesian_arm.hpp>

using namespace stereoguide;

// 1. Your arm: implement robot::Arm (Cartesian moves in the base frame, metres). A real one would
//    talk to its controller; this one forwards to the simulated arm.
class MyArm final : public robot::Arm {
 public:
  explicit MyArm(sim::CartesianArm& driver) : driver_(driver) {}
  std::optional<robot::ArmRefusal> move_to(const Eigen::Vector3d& p) override {
    return driver_.move_to(p);
  }
  Eigen::Vector3d commanded_position() const override { return driver_.commanded_position(); }
  Eigen::Vector3d reported_position() const override { return driver_.reported_position(); }
  bool motion_done() const override { return driver_.motion_done(); }
  void advance(double dt_s) override { driver_.advance(dt_s); }  // a real arm: wait dt_s
  void open_gripper() override { driver_.open_gripper(); }
  void close_gripper() override { driver_.close_gripper(); }
  robot::GripperState gripper() const override { return driver_.gripper(); }
  robot::ArmLimits limits() const override { return driver_.limits(); }
  robot::ArmWorkspace workspace() const override { return driver_.workspace(); }

 private:
  sim::CartesianArm& driver_;
};

// 2. Your corner measurements: the held corner F (moves with the arm) and the target corner T in
//    both images. Here they are projected from the simulator's truth.
class ProjectedCorners final : public handeye::StereoCornerSource {
 public:
  ProjectedCorners(const sim::ActiveHead& head, const sim::CartesianArm& arm,
                   Eigen::Vector3d target)
      : head_(head), arm_(arm), target_(target) {}
  handeye::MeasurementOutcome measure(handeye::PointSet) override {
    auto stereo = [&](const Eigen::Vector3d& p) {
      return handeye::StereoPixel{*head_.project(robot::HeadCamera::left, p),
                                  *head_.project(robot::HeadCamera::right, p)};
    };
    handeye::MeasurementOutcome out;
    out.value = handeye::StereoMeasurement{.target = stereo(target_),
                                           .reference = stereo(arm_.true_position())};
    return out;
  }

 private:
  const sim::ActiveHead& head_;
  const sim::CartesianArm& arm_;
  Eigen::Vector3d target_;
};

int main() {
  const Eigen::Vector3d target(2.0, 0.02, -0.03), start(2.0, 0.12, 0.05);  // base frame, metres
  // The arm reaches a 1 m box around the work area, 2 m in front of the head.
  const robot::ArmWorkspace reach{.min_base_m = {1.5, -0.5, -0.5}, .max_base_m = {2.5, 0.5, 0.5}};
  sim::CartesianArm driver(sim::CartesianArmConfig{.workspace = reach}, start);
  MyArm arm(driver);
  sim::ActiveHead head(sim::ActiveHeadConfig{}, [] { return sim::Scene{}; });
  for (auto cam : {robot::HeadCamera::left, robot::HeadCamera::right})  // look at the target
    head.set_pan_tilt(cam, head.pan_tilt_toward(cam, target));
  ProjectedCorners corners(head, driver, target);
  // 3. The loop never uses the camera-to-robot transform: it learns the image-to-robot map.
  const handeye::ServoResult r = handeye::ServoLoop(handeye::ServoConfig{}).run(arm, head, corners);
  const double error_mm = 1e3 * (driver.true_position() - target).norm();
  std::printf("%s after %d moves: %.3f mm from the target\n", handeye::to_string(r.status), r.moves,
              error_mm);
  return r.status == handeye::ServoStatus::converged ? 0 : 1;
}
