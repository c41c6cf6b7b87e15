#include <pybind11/stl.h>

#include "bindings.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::python {

cv::Mat bgr_image_view(const py::array& array, const std::string& what, py::object& keep) {
  if (!array.dtype().is(py::dtype::of<std::uint8_t>()) || array.ndim() != 3 || array.shape(2) != 3)
    throw Error("expected an H x W x 3 uint8 BGR image (as cv2.imread gives), got dtype " +
                    py::str(array.dtype()).cast<std::string>() + " with " +
                    std::to_string(array.ndim()) + " dimensions",
                what);
  // A C-contiguous array is used in place; a strided view (a crop, a flip) is copied once.
  auto contiguous = py::array_t<std::uint8_t, py::array::c_style>::ensure(array);
  keep = contiguous;
  return cv::Mat(static_cast<int>(contiguous.shape(0)), static_cast<int>(contiguous.shape(1)),
                 CV_8UC3, const_cast<std::uint8_t*>(contiguous.data()));
}

py::array bgr_array(const cv::Mat& image) {
  cv::Mat owned = image.isContinuous() ? image : image.clone();
  auto* holder = new cv::Mat(owned);
  py::capsule release(holder, [](void* p) { delete static_cast<cv::Mat*>(p); });
  return py::array_t<std::uint8_t>(
      {owned.rows, owned.cols, owned.channels()},
      {static_cast<py::ssize_t>(owned.step[0]), static_cast<py::ssize_t>(owned.elemSize()),
       static_cast<py::ssize_t>(1)},
      owned.data, release);
}

py::object to_python(const nlohmann::json& value) {
  // nlohmann writes doubles with round-trip precision and Python's json parses them exactly, so
  // the values are the CLI's to the last digit.
  // Looked up per call (sys.modules makes it cheap): a static py::object would be released after
  // the interpreter has shut down.
  return py::module_::import("json").attr("loads")(value.dump());
}

nlohmann::json to_json(const py::handle& value) {
  return nlohmann::json::parse(
      py::module_::import("json").attr("dumps")(value).cast<std::string>());
}

KeywordOptions::KeywordOptions(py::kwargs kwargs, std::string function)
    : kwargs_(py::dict(kwargs)), function_(std::move(function)) {}

void KeywordOptions::finish() const {
  if (kwargs_.empty()) return;
  std::string keys;
  for (const auto& item : kwargs_)
    keys += (keys.empty() ? "" : ", ") + py::str(item.first).cast<std::string>();
  throw Error("unknown option(s): " + keys, function_);
}

void KeywordOptions::wrong_type(const char* key) const {
  throw Error("wrong type for option " + std::string(key) + ": " +
                  py::str(py::type::of(kwargs_[key])).cast<std::string>(),
              function_ + ":" + key);
}

}  // namespace stereoguide::python
