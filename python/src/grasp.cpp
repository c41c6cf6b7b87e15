// GraspController: paper A's ball-grasp loop (ball/grasp_controller.hpp) driving a Python
// PanTiltHead and Arm (python/src/servo.cpp binds both interfaces).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "stereoguide/ball/grasp_controller.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::python {

namespace {

using ball::GraspControllerOptions;
using ball::GraspControlStep;

GraspControllerOptions grasp_options(const py::kwargs& kwargs) {
  GraspControllerOptions o;
  KeywordOptions k(kwargs, "GraspController");
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> region;
  k.read("use_prediction", o.use_prediction);
  k.read("head_gain_per_s", o.head_gain_per_s);
  k.read("head_feedforward", o.head_feedforward);
  k.read("close_tolerance_m", o.close_tolerance_m);
  k.read("gripper_close_time_s", o.gripper_close_time_s);
  k.read("max_intercept_horizon_s", o.max_intercept_horizon_s);
  k.read("ride_along_radius_m", o.ride_along_radius_m);
  k.read("lost_timeout_s", o.lost_timeout_s);
  k.read("horizontal_motion", o.horizontal_motion);
  k.read("ball_region", region);
  k.finish();
  if (region) o.ball_region = GraspControllerOptions::Region{region->first, region->second};
  ball::validate_grasp_options(o, "GraspController");
  return o;
}

}  // namespace

void bind_grasp(py::module_& m) {
  py::class_<GraspControlStep>(m, "GraspStep",
                               "What GraspController.update did this frame (base frame, metres).")
      .def_property_readonly(
          "phase", [](const GraspControlStep& s) { return ball::to_string(s.phase); },
          "'searching', 'tracking', 'closing' or 'closed'")
      .def_readonly("ball_base", &GraspControlStep::ball_base,
                    "filtered ball position (3,), None without a track")
      .def_readonly("ball_velocity_base", &GraspControlStep::ball_velocity_base,
                    "filtered ball velocity (3,), m/s, None without a track")
      .def_readonly("arm_target_base", &GraspControlStep::arm_target_base,
                    "what the arm was told this frame (3,), None when it was not")
      .def_readonly("intercept_s", &GraspControlStep::intercept_s,
                    "time ahead of the committed intercept (prediction only)")
      .def_readonly("image_error_rad", &GraspControlStep::image_error_rad,
                    "(atan(x/z), atan(y/z)) of the ball in the left camera")
      .def_readonly("measurement_used", &GraspControlStep::measurement_used,
                    "this frame's sighting updated the filter")
      .def_readonly("predicted_close_distance_m", &GraspControlStep::predicted_close_distance_m,
                    "predicted |ball - hand| when a gripper closed now would have closed")
      .def_readonly("relative_speed_mps", &GraspControlStep::relative_speed_mps,
                    "|hand velocity - ball velocity|")
      .def_readonly("close_commanded", &GraspControlStep::close_commanded,
                    "the gripper was told to close this frame")
      .def("__repr__", [](const GraspControlStep& s) {
        return std::string("<GraspStep ") + ball::to_string(s.phase) + ">";
      });
  py::class_<ball::GraspController>(
      m, "GraspController",
      R"(Keep a ball at the image centre with a pan/tilt head and grasp it with an arm (docs/ball.md).

GraspController(head, arm, **options): head a PanTiltHead, arm an Arm (Python subclasses or
any implementation); both must outlive the controller (it keeps them alive). Options:
use_prediction (True), head_gain_per_s (12), head_feedforward (True), close_tolerance_m
(0.008), gripper_close_time_s (0.1), max_intercept_horizon_s (1.5), ride_along_radius_m (0.10),
lost_timeout_s (0.5), horizontal_motion (True), ball_region (((min_x, min_y), (max_x, max_y)),
base frame: predictions bounce at its edges). Raises stereoguide.Error on a bad option.)")
      .def(py::init([](robot::PanTiltHead& head, robot::Arm& arm, const py::kwargs& kwargs) {
             return std::make_unique<ball::GraspController>(head, arm, grasp_options(kwargs));
           }),
           py::arg("head"), py::arg("arm"), py::keep_alive<1, 2>(), py::keep_alive<1, 3>())
      .def(
          "update",
          [](ball::GraspController& c, double capture_time_s, const robot::PanTilt& joints,
             std::optional<Eigen::Vector3d> p_left, std::optional<Eigen::Matrix3d> covariance,
             std::optional<double> now_s) {
            const double now = now_s.value_or(capture_time_s);
            if (!(now >= capture_time_s))
              throw Error("now_s must not be before capture_time_s", "GraspController.update");
            ball::BallSighting s{
                .capture_time_s = capture_time_s, .joints_at_capture = joints, .p_left = p_left};
            if (covariance) s.covariance_left = *covariance;
            py::gil_scoped_release release;  // the head's and arm's Python methods take it back
            return c.update(s, now);
          },
          py::arg("capture_time_s"), py::arg("joints_at_capture"), py::arg("p_left") = py::none(),
          py::arg("covariance_left") = py::none(), py::arg("now_s") = py::none(),
          "One perception frame: the ball centre p_left (3,) measured in the left camera (e.g. "
          "BallFrame.position_m; None when not seen) with its 3x3 covariance (default 1e-6 I, "
          "m^2), the head's joint readings when the images were taken, and now_s (default "
          "capture_time_s) when the commands go out. Commands the head and the arm; returns a "
          "GraspStep.")
      .def_property_readonly(
          "phase", [](const ball::GraspController& c) { return ball::to_string(c.phase()); },
          "'searching', 'tracking', 'closing' or 'closed'");
}

}  // namespace stereoguide::python
