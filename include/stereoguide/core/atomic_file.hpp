#pragma once
// Superseded by output_files.hpp (the one output layer) and image_file.hpp; kept so that code
// written against the old names still compiles and goes through the same checked writes.
#include <filesystem>
#include <opencv2/core.hpp>
#include <string_view>

#include "stereoguide/core/image_file.hpp"
#include "stereoguide/core/output_files.hpp"

namespace stereoguide {

inline void write_text_atomically(const std::filesystem::path& path, std::string_view text) {
  write_file(path, text);
}
inline void write_image_atomically(const std::filesystem::path& path, const cv::Mat& image) {
  write_image_file(path, image);
}

}  // namespace stereoguide
