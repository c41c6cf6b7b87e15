// PYBIND11_MODULE: the package stereoguide's extension (python/stereoguide/__init__.py re-exports
// it).
#include "bindings.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/version.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_stereoguide, m) {
  m.doc() = "stereoguide: stereo-vision guidance of robots (C++ library bindings)";
  m.attr("__version__") = std::string(stereoguide::kVersion);
  // stereoguide.Error: a ValueError carrying the problem and where it is (file and key, option).
  // Never destroyed: a static's destructor would run after the interpreter has shut down.
  static auto& error = *new py::exception<stereoguide::Error>(m, "Error", PyExc_ValueError);
  error.doc() =
      "A malformed file or argument. str(e) is 'problem (where)'; e.problem and e.where hold the "
      "parts (where: file and key such as 'rig.yaml:M1', or the function and option).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const stereoguide::Error& e) {
      // The class called as a Python callable (py::exception::operator() would only set the error).
      py::object instance = py::handle(error.ptr())(py::str(e.what()));
      instance.attr("problem") = e.problem();
      instance.attr("where") = e.where();
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });
  stereoguide::python::bind_rig(m);
  stereoguide::python::bind_stairs(m);
  stereoguide::python::bind_ball(m);
  stereoguide::python::bind_sim(m);
  stereoguide::python::bind_calib(m);
  stereoguide::python::bind_obstacles(m);
  stereoguide::python::bind_servo(m);
  stereoguide::python::bind_grasp(m);  // after bind_servo: uses its Arm and PanTiltHead
}
