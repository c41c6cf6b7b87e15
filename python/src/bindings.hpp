#pragma once
// The Python module's parts, one file each (module.cpp puts them together), and the conversions
// they share. Thin: every check and algorithm is the library's; these files convert and call.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

namespace stereoguide::python {

namespace py = pybind11;

void bind_rig(py::module_& m);
void bind_stairs(py::module_& m);
void bind_ball(py::module_& m);
void bind_sim(py::module_& m);
void bind_calib(py::module_& m);
void bind_obstacles(py::module_& m);
void bind_servo(py::module_& m);
void bind_grasp(py::module_& m);

// A BGR image from an H×W×3 uint8 numpy array: a view of the array's memory when it is
// C-contiguous (no copy), else a contiguous copy held by `keep`. Throws Error naming `what`
// on another shape or dtype. The array (or `keep`) must outlive the Mat.
cv::Mat bgr_image_view(const py::array& array, const std::string& what, py::object& keep);
// An H×W×3 uint8 array sharing the Mat's pixels (the Mat's reference count keeps them alive).
py::array bgr_array(const cv::Mat& image);
// JSON as Python values (dict, list, float, int, str, bool, None), doubles exactly.
py::object to_python(const nlohmann::json& value);
nlohmann::json to_json(const py::handle& value);

// Keyword options read one key at a time; finish() refuses keys nobody asked for, naming them.
class KeywordOptions {
 public:
  KeywordOptions(py::kwargs kwargs, std::string function);
  template <typename T>
  void read(const char* key, T& value) {
    if (!kwargs_.contains(key)) return;
    try {
      value = kwargs_[key].cast<T>();
    } catch (const py::cast_error&) {
      wrong_type(key);
    }
    PyDict_DelItemString(kwargs_.ptr(), key);
  }
  void finish() const;

 private:
  [[noreturn]] void wrong_type(const char* key) const;
  py::dict kwargs_;
  std::string function_;
};

}  // namespace stereoguide::python
