#pragma once
// Shared by the fuzz targets: a private scratch file for readers that take a path, a rig for any
// image size, and the one rule every target enforces — stereoguide::Error (a clear message) is an
// expected outcome for hostile input; anything else (a crash, a sanitizer finding, another
// exception type escaping) is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string_view>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::fuzz {

// Writes `bytes` to <private dir>/<name> and returns its path (the same path on every call).
std::filesystem::path scratch_file(const std::string& name, std::string_view bytes);

// The default humanoid head (sim/default_scenes), resized to `size`, with its floor plane.
StereoRig rig_for(cv::Size size);

// Splits "length-prefixed left image, then right image" inputs: the first 4 bytes are the left
// image's length (little endian); without a valid length both views decode the same bytes.
void split_pair(const std::uint8_t* data, std::size_t size, std::string_view& left,
                std::string_view& right);

// An 8-bit BGR image decoded by OpenCV, or empty. Images larger than `max_pixels` are refused
// (decoding a 30000×30000 header would only measure allocation).
cv::Mat decode_bgr(std::string_view bytes, int max_pixels = 1 << 20);

}  // namespace stereoguide::fuzz
