// calibrate: stereo calibration from chessboard image pairs (calib/stereo_calibration.hpp).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <vector>

#include "bindings.hpp"
#include "stereoguide/calib/calibration_json.hpp"
#include "stereoguide/calib/stereo_calibration.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::python {

void bind_calib(py::module_& m) {
  using calib::StereoCalibration;
  py::class_<StereoCalibration>(m, "Calibration", "The result of calibrate().")
      .def_readonly("rig", &StereoCalibration::rig, "the calibrated StereoRig (no ground plane)")
      .def_property_readonly(
          "method",
          [](const StereoCalibration& c) {
            return c.method == calib::CalibrationMethod::opencv ? "opencv" : "ekf";
          },
          "'opencv' or 'ekf'")
      .def_property_readonly(
          "rms_left_px", [](const StereoCalibration& c) { return c.left.rms_px; },
          "the left camera's reprojection RMS, pixels")
      .def_property_readonly(
          "rms_right_px", [](const StereoCalibration& c) { return c.right.rms_px; },
          "the right camera's reprojection RMS, pixels")
      .def_readonly("rms_stereo_px", &StereoCalibration::rms_stereo_px,
                    "stereoCalibrate's RMS over both cameras")
      .def_property_readonly(
          "baseline_m", [](const StereoCalibration& c) { return c.rig.baseline_m(); },
          "|T| of the calibrated rig, metres")
      .def_property_readonly(
          "pairs_used", [](const StereoCalibration& c) { return c.views.size(); },
          "pairs with the board found in both images")
      .def_property_readonly(
          "pairs_skipped",
          [](const StereoCalibration& c) {
            py::list out;
            for (const auto& s : c.skipped)
              out.append(py::dict(py::arg("left") = s.left_name, py::arg("right") = s.right_name,
                                  py::arg("reason") = s.reason));
            return out;
          },
          "pairs without the board in one image: dicts with left, right, reason")
      .def_readonly("ekf_converged", &StereoCalibration::ekf_converged,
                    "method \"ekf\": every filter settled (always True for \"opencv\")")
      .def(
          "to_dict",
          [](const StereoCalibration& c, const std::string& rig_path) {
            return to_python(calib::calibration_json(c, rig_path));
          },
          py::arg("rig_path") = "",
          "The object `stereoguide calibrate` prints, same keys and values; its \"rig\" is "
          "rig_path (None when not given: calibrate() writes no file).")
      .def("__repr__", [](const StereoCalibration& c) {
        return "<Calibration " + std::to_string(c.views.size()) + " pairs, rms_stereo_px " +
               std::to_string(c.rms_stereo_px) + ">";
      });
  m.def(
      "calibrate",
      [](const std::vector<std::filesystem::path>& left,
         const std::vector<std::filesystem::path>& right, std::pair<int, int> board,
         double square_m, const std::string& method) {
        if (left.size() != right.size())
          throw Error("left and right lists differ in length (" + std::to_string(left.size()) +
                          " vs " + std::to_string(right.size()) + ")",
                      "calibrate:left_paths/right_paths");
        const calib::BoardSpec spec{
            .cols = board.first, .rows = board.second, .square_m = square_m};
        calib::validate_board(spec, "calibrate:board", "calibrate:square_m");
        const calib::CalibrationMethod how =
            calib::parse_calibration_method(method, "calibrate:method");
        py::gil_scoped_release release;
        const auto corners = calib::detect_stereo_corners(left, right, spec);
        StereoCalibration cal = calib::calibrate_stereo(corners, spec, how);
        // As the CLI: a set that does not fit one rig is refused, not returned.
        if (const auto why = calib::stereo_inconsistency(cal))
          throw Error(*why, "calibrate:left_paths/right_paths");
        return cal;
      },
      py::arg("left_paths"), py::arg("right_paths"), py::arg("board") = std::pair<int, int>{9, 6},
      py::arg("square_m") = 0.025, py::arg("method") = "opencv",
      R"(Calibrate a stereo rig from chessboard image pairs (docs/calibration.md).

left_paths, right_paths: image files, paired in order. board: inner corners (columns, rows).
square_m: the square size in metres. method: "opencv" (calibrateCamera + stereoCalibrate) or
"ekf" (the paper's extended Kalman filter). Pairs where the board is not found in an image are
skipped (Calibration.pairs_skipped); fewer than 3 usable pairs, or pairs that do not fit one
rig, raise stereoguide.Error. Releases the GIL. Write the rig with write_rig(path, cal.rig).)");
}

}  // namespace stereoguide::python
