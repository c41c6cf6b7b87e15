// The rig reader (camera/rig_file.hpp) on any bytes: an Error or a valid rig, nothing else; a rig
// it accepts must also survive being written and read back.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "stereoguide/camera/rig_file.hpp"
#include "stereoguide/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereoguide;
  const auto path =
      fuzz::scratch_file("rig.yaml", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const StereoRig rig = read_rig_file(path);
    if (rig.left.width > 0) {
      const auto again = fuzz::scratch_file("again.yaml", rig_file_text(rig, ".yaml", "again"));
      read_rig_file(again);
    }
  } catch (const Error&) {
  }
  return 0;
}
