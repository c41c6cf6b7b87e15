#include "stereoguide/core/image_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "stereoguide/core/error.hpp"

namespace stereoguide {

cv::Mat read_image(const std::filesystem::path& path, int flags) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error("image file not found", path.string());
  if (std::filesystem::is_directory(path, ec))
    throw Error("is a directory, not an image", path.string());
  // OpenCV says only "empty image" for a file it may not read; give the OS's reason.
  if (::access(path.c_str(), R_OK) != 0)
    throw Error(std::string("cannot read: ") + std::strerror(errno), path.string());
  cv::Mat image;
  try {
    image = cv::imread(path.string(), flags);
  } catch (const cv::Exception& e) {
    throw Error("cannot decode image: " + e.err, path.string());
  }
  if (image.empty()) throw Error("cannot decode image (corrupt or not an image)", path.string());
  return image;
}

}  // namespace stereoguide
