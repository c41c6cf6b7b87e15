// The moves file of `calibrate-arm` (calib/arm_to_reference.hpp): read, then solved, on any bytes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "stereoguide/calib/arm_to_reference.hpp"
#include "stereoguide/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereoguide;
  const auto path =
      fuzz::scratch_file("moves.json", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const auto moves = calib::read_moves_file(path.string());
    calib::calibrate_arm_to_reference(moves, {}, path.string());
  } catch (const Error&) {
  }
  return 0;
}
