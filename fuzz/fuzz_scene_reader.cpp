// The scene reader (sim/scene_file.hpp) on any bytes: an Error or a scene, nothing else.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/sim/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereoguide;
  const auto path =
      fuzz::scratch_file("scene.yaml", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    sim::read_scene_file(path);
  } catch (const Error&) {
  }
  return 0;
}
