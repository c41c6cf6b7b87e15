#pragma once
// Reading an image a user named, with an error that says which file and why.
#include <filesystem>
#include <opencv2/core.hpp>

namespace stereoguide {

// Reads an image or throws Error naming the file (missing, unreadable with the OS's reason, not
// an image).
cv::Mat read_image(const std::filesystem::path& path, int flags = 1 /* cv::IMREAD_COLOR */);

}  // namespace stereoguide
