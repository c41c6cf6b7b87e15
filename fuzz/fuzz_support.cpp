#include "fuzz_support.hpp"

#include <unistd.h>

#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "stereoguide/sim/default_scenes.hpp"

namespace stereoguide::fuzz {

std::filesystem::path scratch_file(const std::string& name, std::string_view bytes) {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("stereoguide-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path path = dir / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

StereoRig rig_for(cv::Size size) {
  StereoRig rig = sim::humanoid_head_rig();
  const double scale = static_cast<double>(size.width) / rig.left.width;
  for (BrownCamera* c : {&rig.left, &rig.right}) {
    c->fx *= scale;
    c->fy *= scale;
    c->cx = (size.width - 1) / 2.0;
    c->cy = (size.height - 1) / 2.0;
    c->width = size.width;
    c->height = size.height;
  }
  rig.ground = sim::ground_plane_in_camera(sim::humanoid_head_pose());
  return rig;
}

void split_pair(const std::uint8_t* data, std::size_t size, std::string_view& left,
                std::string_view& right) {
  const auto* chars = reinterpret_cast<const char*>(data);
  std::uint32_t n = 0;
  if (size >= 4) std::memcpy(&n, data, 4);
  if (size >= 4 && n <= size - 4) {
    left = std::string_view(chars + 4, n);
    right = std::string_view(chars + 4 + n, size - 4 - n);
  } else {
    left = right = std::string_view(chars, size);
  }
}

cv::Mat decode_bgr(std::string_view bytes, int max_pixels) {
  if (bytes.empty()) return {};
  const std::vector<uchar> buffer(bytes.begin(), bytes.end());
  cv::Mat image;
  try {
    image = cv::imdecode(buffer, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    return {};
  }
  if (image.empty() || image.total() > static_cast<std::size_t>(max_pixels)) return {};
  return image;
}

}  // namespace stereoguide::fuzz
