// detect_obstacles: off-floor regions from the ground-plane constraint
// (obstacles/off_plane_segmentation.hpp, obstacles/obstacle_json.hpp).
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/obstacles/obstacle_json.hpp"
#include "stereoguide/obstacles/off_plane_segmentation.hpp"

namespace stereoguide::python {

namespace {

// The result keeps only what to_dict() and the attributes need (not the diagnostic images).
struct ObstacleResult {
  nlohmann::json json;
};

}  // namespace

void bind_obstacles(py::module_& m) {
  py::class_<ObstacleResult>(m, "ObstacleResult",
                             "Off-floor regions, largest first (left camera frame, metres).")
      .def_property_readonly(
          "count", [](const ObstacleResult& r) { return r.json["count"].get<int>(); },
          "number of regions")
      .def_property_readonly(
          "threshold", [](const ObstacleResult& r) { return r.json["threshold"].get<double>(); },
          "the grey-level difference above which a pixel is off the floor")
      .def_property_readonly(
          "regions", [](const ObstacleResult& r) { return to_python(r.json["regions"]); },
          "dicts with bbox_px, area_px, footprint_m, nearest_m, nearest_distance_m, "
          "cut_by_image_border")
      .def(
          "to_dict", [](const ObstacleResult& r) { return to_python(r.json); },
          "The object `stereoguide obstacles` prints, with the same keys and values.");
  m.def(
      "detect_obstacles",
      [](const StereoRig& rig, const py::array& left, const py::array& right,
         const py::kwargs& kwargs) {
        obstacles::OffPlaneOptions o;
        KeywordOptions k(kwargs, "detect_obstacles");
        k.read("min_area_px", o.min_area_px);
        k.read("threshold_factor", o.threshold_factor);
        k.read("min_threshold", o.min_threshold);
        k.finish();
        py::object keep_left, keep_right;
        const cv::Mat l = bgr_image_view(left, "detect_obstacles:left", keep_left);
        const cv::Mat r = bgr_image_view(right, "detect_obstacles:right", keep_right);
        obstacles::check_off_plane_input(rig, l, r, o, "detect_obstacles");
        py::gil_scoped_release release;
        return ObstacleResult{
            obstacles::off_plane_json(obstacles::segment_off_plane(rig, l, r, o))};
      },
      py::arg("rig"), py::arg("left"), py::arg("right"),
      R"(Find what stands off the floor in one stereo pair (the floor-homography constraint, docs/methods.md).

rig: a StereoRig with a ground plane; left, right: H x W x 3 uint8 BGR arrays of its size.
Options (keywords): min_area_px (150), threshold_factor (4), min_threshold (12 grey levels).
Returns an ObstacleResult. Raises stereoguide.Error on bad input. Releases the GIL.)");
}

}  // namespace stereoguide::python
