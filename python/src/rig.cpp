// read_rig / write_rig and StereoRig (camera/rig_file.hpp, camera/stereo_rig.hpp).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::python {

namespace {

Eigen::Matrix3d camera_matrix(const BrownCamera& c) {
  Eigen::Matrix3d K;
  K << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1;
  return K;
}

Eigen::VectorXd distortion(const BrownCamera& c) {
  const int n = static_cast<int>(c.model);
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d[i] = c.dist[static_cast<std::size_t>(i)];
  return d;
}

}  // namespace

void bind_rig(py::module_& m) {
  py::class_<StereoRig>(m, "StereoRig",
                        "A calibrated stereo pair. The left camera is the reference frame; "
                        "X_right = R @ X_left + T (OpenCV's stereoCalibrate convention). Metres.")
      .def_property_readonly("baseline_m", &StereoRig::baseline_m, "|T|, metres")
      .def_property_readonly(
          "K_left", [](const StereoRig& r) { return camera_matrix(r.left); },
          "left camera matrix (3x3)")
      .def_property_readonly(
          "D_left", [](const StereoRig& r) { return distortion(r.left); },
          "left distortion, OpenCV order (k1, k2, p1, p2, k3[, k4, k5, k6])")
      .def_property_readonly(
          "K_right", [](const StereoRig& r) { return camera_matrix(r.right); },
          "right camera matrix (3x3)")
      .def_property_readonly(
          "D_right", [](const StereoRig& r) { return distortion(r.right); }, "right distortion")
      .def_property_readonly(
          "R", [](const StereoRig& r) { return Eigen::Matrix3d(r.T_right_left.linear()); },
          "rotation of the right camera w.r.t. the left (3x3)")
      .def_property_readonly(
          "T", [](const StereoRig& r) { return Eigen::Vector3d(r.T_right_left.translation()); },
          "translation, metres (3,)")
      .def_property_readonly(
          "image_size",
          [](const StereoRig& r) { return py::make_tuple(r.left.width, r.left.height); },
          "(width, height) in pixels")
      .def_property(
          "ground_plane",
          [](const StereoRig& r) -> std::optional<Eigen::Vector4d> {
            if (!r.ground) return std::nullopt;
            return Eigen::Vector4d(r.ground->normal_left.x(), r.ground->normal_left.y(),
                                   r.ground->normal_left.z(), r.ground->d_m);
          },
          [](StereoRig& r, const std::optional<Eigen::Vector4d>& plane) {
            StereoRig changed = r;
            if (plane)
              changed.ground = GroundPlane{.normal_left = plane->head<3>(), .d_m = (*plane)[3]};
            else
              changed.ground.reset();
            validate_rig(changed, "StereoRig");  // |n| = 1, d > 0: the rig-file checks
            r = changed;
          },
          "floor plane [nx, ny, nz, d] in the left camera frame (n . X + d = 0, |n| = 1, d the "
          "camera height), or None")
      .def("__repr__", [](const StereoRig& r) {
        return "<StereoRig " + std::to_string(r.left.width) + "x" + std::to_string(r.left.height) +
               ", baseline " + std::to_string(r.baseline_m()) + " m" +
               (r.ground ? ", with ground plane>" : ">");
      });
  m.def("read_rig", &read_rig_file, py::arg("path"),
        "Read and validate a rig file (any form docs/rig-file.md lists). Raises stereoguide.Error "
        "naming the file and key.");
  m.def("write_rig", &write_rig_file, py::arg("path"), py::arg("rig"),
        "Write a rig file (format from the extension: .yaml, .json, .xml), atomically.");
}

}  // namespace stereoguide::python
