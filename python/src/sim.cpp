// render_scene: the simulator's stereo pair with its rig and exact truth (sim/scene_file.hpp), so
// Python users can make their own test data.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "bindings.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/sim/scene_file.hpp"

namespace stereoguide::python {

namespace {

// A scene given as a dict goes through the same validated reader as a file: written as JSON to a
// private temporary folder (a `rig_file` key in it must then be an absolute path).
sim::SceneFile scene_from_dict(const py::dict& scene) {
  const std::string text = to_json(scene).dump();
  std::random_device seed;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("stereoguide-scene-" + std::to_string(seed()) + std::to_string(seed()));
  std::filesystem::create_directory(dir);
  const auto path = dir / "scene.json";
  struct Cleanup {
    std::filesystem::path dir;
    ~Cleanup() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  } cleanup{dir};
  {
    std::ofstream out(path);
    out << text;
    if (!out) throw Error("cannot write a temporary scene file", path.string());
  }
  try {
    return sim::read_scene_file(path);
  } catch (const Error& e) {
    // Name the dict's key, not the temporary file.
    std::string where = e.where();
    const std::string prefix = path.string();
    if (where.rfind(prefix, 0) == 0) where = "scene" + where.substr(prefix.size());
    throw Error(e.problem(), where);
  }
}

}  // namespace

void bind_sim(py::module_& m) {
  m.def(
      "render_scene",
      [](const py::object& scene, bool return_rig) {
        const sim::SceneFile file = py::isinstance<py::dict>(scene)
                                        ? scene_from_dict(scene.cast<py::dict>())
                                        : sim::read_scene_file(scene.cast<std::filesystem::path>());
        sim::RenderedScene rendered;
        {
          py::gil_scoped_release release;
          rendered = sim::render_scene_file(file);
        }
        py::object left = bgr_array(rendered.images.left), right = bgr_array(rendered.images.right);
        py::object truth = to_python(rendered.truth);
        if (return_rig) return py::make_tuple(left, right, truth, rendered.rig);
        return py::make_tuple(left, right, truth);
      },
      py::arg("scene"), py::arg("return_rig") = false,
      R"(Render a scene (docs/scene-format.md) to a stereo pair.

scene: a scene file path (YAML or JSON), or a dict with the same keys.
Returns (left, right, truth): H x W x 3 uint8 BGR arrays and the truth dict (what
`stereoguide sim render` writes to truth.json); with return_rig=True also the StereoRig
(with the exact ground plane when the floor is enabled), as (left, right, truth, rig).
Raises stereoguide.Error naming the key of a bad scene. Releases the GIL while rendering.)");
}

}  // namespace stereoguide::python
