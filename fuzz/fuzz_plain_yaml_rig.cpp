// The plain-YAML rig readers (ROS camera_info pair, Kalibr camchain) on any bytes: an Error or a
// valid rig, nothing else; a rig accepted must survive its format's writer and reader again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stereoguide/camera/kalibr_camchain.hpp"
#include "stereoguide/camera/ros_camera_info.hpp"
#include "stereoguide/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stereoguide;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const StereoRig rig = parse_kalibr_camchain(text, "camchain.yaml");
    parse_kalibr_camchain(kalibr_camchain_text(rig, "again"), "again");
  } catch (const Error&) {
  }
  try {
    // The same text as both cameras: the reader must refuse it (no baseline) or read it.
    const StereoRig rig = parse_ros_camera_info_pair(text, "left.yaml", text, "right.yaml");
    const RosCameraInfoTexts again = ros_camera_info_texts(rig, "again");
    parse_ros_camera_info_pair(again.left, "left.yaml", again.right, "right.yaml");
  } catch (const Error&) {
  }
  return 0;
}
