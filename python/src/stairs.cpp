// detect_stairs and its result (stairs/stair_detector.hpp, stairs/stair_json.hpp).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/stairs/stair_detector.hpp"
#include "stereoguide/stairs/stair_json.hpp"

namespace stereoguide::python {

namespace {

cv::Scalar hsv(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

stairs::StairOptions stair_options(const py::kwargs& kwargs) {
  stairs::StairOptions o;
  KeywordOptions k(kwargs, "detect_stairs");
  std::optional<std::array<double, 3>> low, high;
  std::string peak = "enhanced";
  k.read("hsv_low", low);
  k.read("hsv_high", high);
  k.read("require_off_plane", o.require_off_plane);
  k.read("min_blob_area_px", o.min_blob_area_px);
  k.read("min_step_height_m", o.min_step_height_m);
  k.read("max_step_height_m", o.max_step_height_m);
  k.read("max_baseline_height_m", o.max_baseline_height_m);
  k.read("border_margin_px", o.border_margin_px);
  k.read("peak_detector", peak);
  k.finish();
  if (low) o.hsv_low = hsv(*low);
  if (high) o.hsv_high = hsv(*high);
  stairs::validate_colour_range(o.hsv_low, o.hsv_high, "detect_stairs:hsv_low/hsv_high");
  if (peak == "nms")
    o.peak_detector = stairs::PeakDetector::nms;
  else if (peak != "enhanced")
    throw Error("unknown peak detector '" + peak + "' (enhanced, nms)",
                "detect_stairs:peak_detector");
  return o;
}

template <typename T>
py::object if_found(const stairs::StairObservation& s, const T& value) {
  return s.found ? py::cast(value) : py::none();
}

}  // namespace

void bind_stairs(py::module_& m) {
  py::class_<stairs::StairObservation>(
      m, "StairResult",
      "What detect_stairs measured. The measured attributes are None when found is False. "
      "Frames: left camera (x right, y down, z forward), metres and degrees.")
      .def_readonly("found", &stairs::StairObservation::found, "a stair was measured")
      .def_readonly("reason", &stairs::StairObservation::reason, "why not found ('' when found)")
      .def_readonly("partial", &stairs::StairObservation::partial,
                    "the baseline touches the image border: only what is measurable")
      .def_readonly("warnings", &stairs::StairObservation::warnings,
                    "what in the images contradicts the rig (empty when they agree)")
      .def_property_readonly(
          "distance_m",
          [](const stairs::StairObservation& s) { return if_found(s, s.combined.distance_m); },
          "along the floor from the point under the left camera to the baseline")
      .def_property_readonly(
          "yaw_deg",
          [](const stairs::StairObservation& s) { return if_found(s, s.combined.yaw_deg); },
          "from the camera's forward direction to the stair's normal, counter-clockwise from above")
      .def_property_readonly(
          "step_height_m",
          [](const stairs::StairObservation& s) { return if_found(s, s.combined.step_height_m); },
          "height of the first riser (None also when no riser top was found)")
      .def_property_readonly(
          "endpoints_m",
          [](const stairs::StairObservation& s) -> py::object {
            if (!s.found) return py::none();
            Eigen::Matrix<double, 2, 3> e;
            e.row(0) = s.combined.endpoints_left_m[0].transpose();
            e.row(1) = s.combined.endpoints_left_m[1].transpose();
            return py::cast(e);
          },
          "the baseline's two end points (2x3), ordered by left-image u")
      .def_property_readonly(
          "uncertainty",
          [](const stairs::StairObservation& s) {
            return to_python(stairs::stair_observation_json(s)["uncertainty"]);
          },
          "1-sigma of distance_m, yaw_deg, step_height_m (a dict), None when not found")
      .def(
          "to_dict",
          [](const stairs::StairObservation& s) {
            return to_python(stairs::stair_observation_json(s));
          },
          "The object `stereoguide stairs` prints, with the same keys and values.")
      .def("__repr__", [](const stairs::StairObservation& s) {
        return s.found ? "<StairResult found distance_m=" + std::to_string(s.combined.distance_m) +
                             " yaw_deg=" + std::to_string(s.combined.yaw_deg) + ">"
                       : "<StairResult not found: " + s.reason + ">";
      });
  m.def(
      "detect_stairs",
      [](const StereoRig& rig, const py::array& left, const py::array& right,
         const py::kwargs& kwargs) {
        const stairs::StairOptions options = stair_options(kwargs);
        py::object keep_left, keep_right;
        const cv::Mat l = bgr_image_view(left, "detect_stairs:left", keep_left);
        const cv::Mat r = bgr_image_view(right, "detect_stairs:right", keep_right);
        py::gil_scoped_release release;  // the detector reads only the Mats
        return stairs::detect_stairs(rig, l, r, options);
      },
      py::arg("rig"), py::arg("left"), py::arg("right"),
      R"(Detect a stair in one stereo pair and measure it (docs/stairs.md).

rig: a StereoRig with a ground plane. left, right: H x W x 3 uint8 BGR arrays of the rig's size.
Options (keywords): hsv_low, hsv_high (OpenCV HSV triples, default (35, 70, 30) and
(90, 255, 255): green; a low H above the high H is a hue range through 0), require_off_plane
(True), min_blob_area_px (300), min_step_height_m (0.03), max_step_height_m (0.40),
max_baseline_height_m (0.06), border_margin_px (3), peak_detector ("enhanced" or "nms").
Returns a StairResult; no stair in view is found=False with a reason, not an exception.
Raises stereoguide.Error on a rig without ground plane, images of another size, unknown options.
The GIL is released while it runs.)");
}

}  // namespace stereoguide::python
