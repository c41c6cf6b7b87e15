// Image decode into detect_stairs (stairs/stair_detector.hpp): any decodable pair, any size up to
// a megapixel, with a rig of that size.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/stairs/stair_detector.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereoguide;
  std::string_view left_bytes, right_bytes;
  fuzz::split_pair(data, size, left_bytes, right_bytes);
  const cv::Mat left = fuzz::decode_bgr(left_bytes);
  cv::Mat right = fuzz::decode_bgr(right_bytes);
  if (left.empty() || left.cols < 2 || left.rows < 2) return 0;
  if (right.size() != left.size()) right = left.clone();
  try {
    stairs::detect_stairs(fuzz::rig_for(left.size()), left, right, {});
  } catch (const Error&) {
  }
  return 0;
}
