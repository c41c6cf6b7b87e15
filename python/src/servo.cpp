// The hand-eye ServoLoop (handeye/servo_loop.hpp) driven through Python implementations of the
// robot interfaces: subclass stereoguide.Arm, stereoguide.ActiveStereoHead and
// stereoguide.CornerSource in Python, and the C++ loop calls their methods.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/handeye/servo_loop.hpp"
#include "stereoguide/robot/pan_tilt_head.hpp"

namespace stereoguide::python {

namespace {

using robot::ArmLimits;
using robot::ArmRefusal;
using robot::ArmWorkspace;
using robot::GripperState;
using robot::HeadCamera;
using robot::PanTilt;

// Trampolines: each virtual looks up the Python override (taking the GIL), pure ones raise
// TypeError naming the missing method.
class PyArm : public robot::Arm {
 public:
  std::optional<ArmRefusal> move_to(const Eigen::Vector3d& p) override {
    PYBIND11_OVERRIDE_PURE(std::optional<ArmRefusal>, robot::Arm, move_to, p);
  }
  Eigen::Vector3d commanded_position() const override {
    PYBIND11_OVERRIDE_PURE(Eigen::Vector3d, robot::Arm, commanded_position, );
  }
  Eigen::Vector3d reported_position() const override {
    PYBIND11_OVERRIDE_PURE(Eigen::Vector3d, robot::Arm, reported_position, );
  }
  bool motion_done() const override { PYBIND11_OVERRIDE_PURE(bool, robot::Arm, motion_done, ); }
  void advance(double dt_s) override { PYBIND11_OVERRIDE_PURE(void, robot::Arm, advance, dt_s); }
  void open_gripper() override {
    PYBIND11_OVERRIDE_NAME(void, PyArm, "open_gripper", open_gripper_default, );
  }
  void close_gripper() override {
    PYBIND11_OVERRIDE_NAME(void, PyArm, "close_gripper", close_gripper_default, );
  }
  GripperState gripper() const override {
    PYBIND11_OVERRIDE_NAME(GripperState, PyArm, "gripper", gripper_default, );
  }
  ArmLimits limits() const override {
    PYBIND11_OVERRIDE_NAME(ArmLimits, PyArm, "limits", limits_default, );
  }
  ArmWorkspace workspace() const override {
    PYBIND11_OVERRIDE_NAME(ArmWorkspace, PyArm, "workspace", workspace_default, );
  }
  // Defaults for what the servo loop does not need: no gripper, the interface's limits.
  void open_gripper_default() {}
  void close_gripper_default() {}
  GripperState gripper_default() const { return GripperState::open; }
  ArmLimits limits_default() const { return {}; }
  ArmWorkspace workspace_default() const { return {}; }
};

class PyHead : public robot::ActiveStereoHead {
 public:
  std::pair<cv::Mat, cv::Mat> capture() override {
    py::gil_scoped_acquire gil;
    const py::function f =
        py::get_override(static_cast<const robot::ActiveStereoHead*>(this), "capture");
    if (!f) throw Error("the head's capture() is not implemented", "ActiveStereoHead.capture");
    const py::tuple pair = f();
    py::object keep_left, keep_right;
    return {bgr_image_view(pair[0], "ActiveStereoHead.capture:left", keep_left).clone(),
            bgr_image_view(pair[1], "ActiveStereoHead.capture:right", keep_right).clone()};
  }
  void set_pan_tilt(HeadCamera camera, const PanTilt& q) override {
    PYBIND11_OVERRIDE_PURE(void, robot::ActiveStereoHead, set_pan_tilt, camera, q);
  }
  PanTilt pan_tilt(HeadCamera camera) const override {
    PYBIND11_OVERRIDE_PURE(PanTilt, robot::ActiveStereoHead, pan_tilt, camera);
  }
  void set_focal_mm(double f) override {
    PYBIND11_OVERRIDE_PURE(void, robot::ActiveStereoHead, set_focal_mm, f);
  }
  double focal_mm() const override {
    PYBIND11_OVERRIDE_PURE(double, robot::ActiveStereoHead, focal_mm, );
  }
  robot::ZoomRange zoom_range() const override {
    PYBIND11_OVERRIDE_PURE(robot::ZoomRange, robot::ActiveStereoHead, zoom_range, );
  }
  robot::SensorSpec sensor() const override {
    PYBIND11_OVERRIDE_PURE(robot::SensorSpec, robot::ActiveStereoHead, sensor, );
  }
};

// T_base_left returns a 4x4 homogeneous matrix in Python (numpy), an Isometry3d here.
class PyPanTiltHead : public robot::PanTiltHead {
 public:
  void command_rate(const robot::PanTiltRate& rate) override {
    PYBIND11_OVERRIDE_PURE(void, robot::PanTiltHead, command_rate, rate);
  }
  void command_target(const PanTilt& target) override {
    PYBIND11_OVERRIDE_PURE(void, robot::PanTiltHead, command_target, target);
  }
  PanTilt joint_angles() const override {
    PYBIND11_OVERRIDE_PURE(PanTilt, robot::PanTiltHead, joint_angles, );
  }
  robot::PanTiltHeadLimits limits() const override {
    PYBIND11_OVERRIDE_NAME(robot::PanTiltHeadLimits, PyPanTiltHead, "limits", limits_default, );
  }
  Eigen::Isometry3d T_base_left(const PanTilt& joints) const override {
    py::gil_scoped_acquire gil;
    const py::function f =
        py::get_override(static_cast<const robot::PanTiltHead*>(this), "T_base_left");
    if (!f) throw Error("the head's T_base_left() is not implemented", "PanTiltHead.T_base_left");
    Eigen::Isometry3d T;
    try {
      T.matrix() = f(joints).cast<Eigen::Matrix4d>();
    } catch (const py::cast_error&) {
      throw Error("must return a 4x4 homogeneous matrix", "PanTiltHead.T_base_left");
    }
    return T;
  }
  void advance(double dt_s) override {
    PYBIND11_OVERRIDE_PURE(void, robot::PanTiltHead, advance, dt_s);
  }
  robot::PanTiltHeadLimits limits_default() const { return {}; }
};

// measure() returns a StereoMeasurement, or None when F or T is not seen (the loop re-measures).
class PyCorners : public handeye::StereoCornerSource {
 public:
  handeye::MeasurementOutcome measure(handeye::PointSet points) override {
    py::gil_scoped_acquire gil;
    const py::function f =
        py::get_override(static_cast<const handeye::StereoCornerSource*>(this), "measure");
    if (!f) throw Error("the corner source's measure() is not implemented", "CornerSource.measure");
    const py::object result = f(points == handeye::PointSet::key ? "key" : "with_auxiliary");
    handeye::MeasurementOutcome out;
    if (result.is_none()) {
      out.failure = handeye::MeasurementFailure::lost_in_both;
      out.detail = "the corner source returned None";
    } else {
      out.value = result.cast<handeye::StereoMeasurement>();
    }
    return out;
  }
};

handeye::ServoConfig servo_config(const py::kwargs& kwargs) {
  handeye::ServoConfig c;
  KeywordOptions k(kwargs, "ServoLoop");
  k.read("max_iterations", c.max_iterations);
  k.read("vertical_offset_m", c.vertical_offset_m);
  k.read("coarse_probe_m", c.coarse_probe_m);
  k.read("fine_probe_m", c.fine_probe_m);
  k.read("max_step_m", c.max_step_m);
  k.read("fine_tolerance_m", c.fine_tolerance_m);
  k.read("target_focal_mm", c.target_focal_mm);
  k.read("fixate", c.fixate);
  k.finish();
  handeye::validate_servo_config(c, "ServoLoop");
  return c;
}

}  // namespace

void bind_servo(py::module_& m) {
  py::enum_<ArmRefusal>(m, "ArmRefusal", "Why an arm refused a move (return it from Arm.move_to).")
      .value("outside_workspace", ArmRefusal::outside_workspace)
      .value("fault", ArmRefusal::fault);
  py::enum_<GripperState>(m, "GripperState", "What Arm.gripper() reports.")
      .value("open", GripperState::open)
      .value("closed", GripperState::closed)
      .value("moving", GripperState::moving);
  py::enum_<HeadCamera>(m, "HeadCamera",
                        "Which camera of an ActiveStereoHead (each has its own pan/tilt unit).")
      .value("left", HeadCamera::left)
      .value("right", HeadCamera::right);
  py::class_<PanTilt>(m, "PanTilt", "Joint angles of one camera's pan/tilt unit, radians.")
      .def(py::init([](double pan, double tilt) {
             return PanTilt{pan, tilt};
           }),
           py::arg("pan_rad") = 0.0, py::arg("tilt_rad") = 0.0)
      .def_readwrite("pan_rad", &PanTilt::pan_rad, "positive turns the optical axis left")
      .def_readwrite("tilt_rad", &PanTilt::tilt_rad, "positive turns the optical axis up");
  py::class_<robot::ZoomRange>(m, "ZoomRange",
                               "The focal lengths a zoom lens reaches, millimetres.")
      .def(py::init([](double lo, double hi) {
             return robot::ZoomRange{lo, hi};
           }),
           py::arg("min_focal_mm"), py::arg("max_focal_mm"))
      .def_readwrite("min_focal_mm", &robot::ZoomRange::min_focal_mm, "widest")
      .def_readwrite("max_focal_mm", &robot::ZoomRange::max_focal_mm, "narrowest");
  py::class_<robot::SensorSpec>(
      m, "SensorSpec",
      "A camera's sensor: size in millimetres and pixels (default 2/3\", 768x576).")
      .def(py::init([](double w_mm, double h_mm, int w_px, int h_px) {
             return robot::SensorSpec{w_mm, h_mm, w_px, h_px};
           }),
           py::arg("width_mm") = 8.8, py::arg("height_mm") = 6.6, py::arg("width_px") = 768,
           py::arg("height_px") = 576)
      .def_readwrite("width_px", &robot::SensorSpec::width_px, "image width, pixels")
      .def_readwrite("height_px", &robot::SensorSpec::height_px, "image height, pixels");
  py::class_<ArmLimits>(m, "ArmLimits", "Motion limits of an arm's reference point.")
      .def(py::init<>())
      .def_readwrite("max_speed_mps", &ArmLimits::max_speed_mps, "|velocity| limit, m/s")
      .def_readwrite("max_accel_mps2", &ArmLimits::max_accel_mps2, "|acceleration| limit, m/s^2")
      .def_readwrite("latency_s", &ArmLimits::latency_s,
                     "delay from a command to the start of its execution, s");
  py::class_<ArmWorkspace>(
      m, "ArmWorkspace",
      "Axis-aligned box of reachable reference-point positions, base frame, metres.")
      .def(py::init([](Eigen::Vector3d lo, Eigen::Vector3d hi) {
             return ArmWorkspace{lo, hi};
           }),
           py::arg("min_base_m"), py::arg("max_base_m"))
      .def_readwrite("min_base_m", &ArmWorkspace::min_base_m, "lower corner (3,)")
      .def_readwrite("max_base_m", &ArmWorkspace::max_base_m, "upper corner (3,)");
  py::class_<robot::Arm, PyArm>(
      m, "Arm",
      "Subclass to drive your arm: move_to(p) (return None or an ArmRefusal), "
      "commanded_position(), "
      "reported_position(), motion_done(), advance(dt_s); optionally limits(), workspace() and the "
      "gripper methods. Base frame, metres.")
      .def(py::init<>())
      .def("move_to", &robot::Arm::move_to, py::arg("p_base"),
           "Start a move of the reference point to p_base (3,), metres; non-blocking. Return None, "
           "or an ArmRefusal when the arm will not go there.")
      .def("commanded_position", &robot::Arm::commanded_position,
           "The last target accepted by move_to, base frame (3,).")
      .def("reported_position", &robot::Arm::reported_position,
           "Where the arm's encoders say the reference point is, base frame (3,).")
      .def("motion_done", &robot::Arm::motion_done, "True once the last move has settled.")
      .def("advance", &robot::Arm::advance, py::arg("dt_s"),
           "Let dt_s seconds pass (a real arm waits; a simulated one steps).")
      .def("limits", &robot::Arm::limits, "The arm's ArmLimits (default: the interface's).")
      .def("workspace", &robot::Arm::workspace,
           "The reachable ArmWorkspace (default: a 2 m cube about the base).");
  py::class_<robot::ActiveStereoHead, PyHead>(
      m, "ActiveStereoHead",
      "Subclass to drive your pan/tilt/zoom stereo head: capture() -> (left, right), "
      "set_pan_tilt(camera, PanTilt), pan_tilt(camera), set_focal_mm(f), focal_mm(), "
      "zoom_range() -> ZoomRange, sensor() -> SensorSpec.")
      .def(py::init<>());
  py::class_<robot::PanTiltRate>(m, "PanTiltRate", "Joint rates of a pan/tilt neck, rad/s.")
      .def(py::init([](double pan, double tilt) {
             return robot::PanTiltRate{pan, tilt};
           }),
           py::arg("pan_radps") = 0.0, py::arg("tilt_radps") = 0.0)
      .def_readwrite("pan_radps", &robot::PanTiltRate::pan_radps, "pan rate, rad/s")
      .def_readwrite("tilt_radps", &robot::PanTiltRate::tilt_radps, "tilt rate, rad/s");
  py::class_<robot::PanTiltHeadLimits>(m, "PanTiltHeadLimits",
                                       "Joint limits of a pan/tilt neck (radians, rad/s, rad/s^2).")
      .def(py::init<>())
      .def_readwrite("min_pan_rad", &robot::PanTiltHeadLimits::min_pan_rad, "rightmost pan")
      .def_readwrite("max_pan_rad", &robot::PanTiltHeadLimits::max_pan_rad, "leftmost pan")
      .def_readwrite("min_tilt_rad", &robot::PanTiltHeadLimits::min_tilt_rad,
                     "lowest tilt (looking down)")
      .def_readwrite("max_tilt_rad", &robot::PanTiltHeadLimits::max_tilt_rad,
                     "highest tilt (looking up)")
      .def_readwrite("max_rate_radps", &robot::PanTiltHeadLimits::max_rate_radps,
                     "per joint, rad/s")
      .def_readwrite("max_accel_radps2", &robot::PanTiltHeadLimits::max_accel_radps2,
                     "per joint, rad/s^2")
      .def("clamp", &robot::PanTiltHeadLimits::clamp, py::arg("q"),
           "q with each joint clipped to its limits");
  py::class_<robot::PanTiltHead, PyPanTiltHead>(
      m, "PanTiltHead",
      "Subclass to drive your stereo head on a pan/tilt neck (robot/pan_tilt_head.hpp): "
      "command_rate(PanTiltRate), command_target(PanTilt), joint_angles() -> PanTilt, "
      "T_base_left(PanTilt) -> 4x4 numpy pose of the left camera in the base frame (OpenCV "
      "camera axes), advance(dt_s); optionally limits() -> PanTiltHeadLimits. Pan positive "
      "turns the optical axis left, tilt positive up; (0, 0) looks along base +x.")
      .def(py::init<>())
      .def("command_rate", &robot::PanTiltHead::command_rate, py::arg("rate"),
           "Joint rates (a PanTiltRate), held until replaced; a joint stops at its limit.")
      .def("command_target", &robot::PanTiltHead::command_target, py::arg("target"),
           "Absolute joint target (a PanTilt, clamped to the limits), approached within the rate "
           "and acceleration limits.")
      .def("joint_angles", &robot::PanTiltHead::joint_angles, "The encoders' PanTilt.")
      .def("limits", &robot::PanTiltHead::limits,
           "The neck's PanTiltHeadLimits (default: the interface's).")
      .def(
          "T_base_left",
          [](const robot::PanTiltHead& h, const PanTilt& q) -> Eigen::Matrix4d {
            return h.T_base_left(q).matrix();
          },
          py::arg("joints"),
          "Left-camera pose in the base frame at these joint angles (4x4; OpenCV camera axes), "
          "from the neck's kinematic model.")
      .def("advance", &robot::PanTiltHead::advance, py::arg("dt_s"), "Let dt_s >= 0 seconds pass.");
  m.def(
      "aim_left_camera_at",
      [](const robot::PanTiltHead& head, const Eigen::Vector3d& p_base, const PanTilt& start) {
        return robot::aim_left_camera_at(head, p_base, start);
      },
      py::arg("head"), py::arg("p_base"), py::arg("start") = PanTilt{},
      "Joint angles (within head.limits()) that put the base-frame point p_base on the left "
      "camera's optical axis, from the head's own T_base_left (a few Gauss-Newton steps from "
      "start).");
  py::class_<handeye::StereoPixel>(m, "StereoPixel", "One point in both images (pixels).")
      .def(py::init([](Eigen::Vector2d l, Eigen::Vector2d r) {
             return handeye::StereoPixel{l, r};
           }),
           py::arg("left_px"), py::arg("right_px"))
      .def_readwrite("left_px", &handeye::StereoPixel::left_px, "(u, v) in the left image")
      .def_readwrite("right_px", &handeye::StereoPixel::right_px, "(u, v) in the right image");
  py::class_<handeye::StereoMeasurement>(m, "StereoMeasurement",
                                         "The target corner T and the arm's reference corner F.")
      .def(py::init([](handeye::StereoPixel target, handeye::StereoPixel reference) {
             handeye::StereoMeasurement m;
             m.target = target;
             m.reference = reference;
             return m;
           }),
           py::arg("target"), py::arg("reference"));
  py::class_<handeye::StereoCornerSource, PyCorners>(
      m, "CornerSource",
      "Subclass: measure(point_set) -> StereoMeasurement, or None when a corner is not seen.")
      .def(py::init<>());
  py::class_<handeye::ServoResult>(m, "ServoResult", "How ServoLoop.run ended and what it took.")
      .def_property_readonly(
          "status", [](const handeye::ServoResult& r) { return handeye::to_string(r.status); },
          "'converged', or why it stopped (e.g. 'outside_workspace', 'iteration_limit')")
      .def_readonly("reason", &handeye::ServoResult::reason, "the stop in words")
      .def_readonly("iterations", &handeye::ServoResult::iterations, "approach and fine steps")
      .def_readonly("moves", &handeye::ServoResult::moves, "arm moves, probes included")
      .def_readonly("measurements", &handeye::ServoResult::measurements,
                    "CornerSource.measure calls")
      .def_readonly("final_residual_m", &handeye::ServoResult::final_residual_m,
                    "|d| at the end of the fine stage, metres")
      .def_readonly("final_move_base_m", &handeye::ServoResult::final_move_base_m,
                    "the last move, base frame (3,), metres")
      .def_readonly("residual_history_m", &handeye::ServoResult::residual_history_m,
                    "|d| after each fine step, metres")
      .def_readonly("M", &handeye::ServoResult::M, "the image-to-robot map at the end");
  py::class_<handeye::ServoLoop>(
      m, "ServoLoop",
      "The uncalibrated hand-eye servo loop (docs/handeye.md). ServoLoop(**options): "
      "max_iterations, vertical_offset_m, coarse_probe_m, fine_probe_m, max_step_m, "
      "fine_tolerance_m, target_focal_mm, fixate.")
      .def(py::init(
          [](const py::kwargs& kwargs) { return handeye::ServoLoop(servo_config(kwargs)); }))
      .def(
          "run",
          [](const handeye::ServoLoop& loop, robot::Arm& arm, robot::ActiveStereoHead& head,
             handeye::StereoCornerSource& corners) {
            py::gil_scoped_release release;  // the Python methods take it back when called
            return loop.run(arm, head, corners);
          },
          py::arg("arm"), py::arg("head"), py::arg("corners"),
          "Run the loop to convergence or a stop; returns a ServoResult (status and reason).");
}

}  // namespace stereoguide::python
