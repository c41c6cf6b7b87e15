// The ball's frame path (ball/stereo_ball_tracker.hpp): decoded pairs through the tracker, three
// frames so the filter's prediction and update run too.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "stereoguide/ball/stereo_ball_tracker.hpp"
#include "stereoguide/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereoguide;
  std::string_view left_bytes, right_bytes;
  fuzz::split_pair(data, size, left_bytes, right_bytes);
  const cv::Mat left = fuzz::decode_bgr(left_bytes);
  cv::Mat right = fuzz::decode_bgr(right_bytes);
  if (left.empty() || left.cols < 2 || left.rows < 2) return 0;
  if (right.size() != left.size()) right = left.clone();
  try {
    ball::StereoBallTracker tracker(fuzz::rig_for(left.size()));
    for (int frame = 0; frame < 3; ++frame) tracker.process(left, right, frame / 30.0);
  } catch (const Error&) {
  }
  return 0;
}
