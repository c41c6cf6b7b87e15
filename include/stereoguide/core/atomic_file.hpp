#pragma once
// Output files appear whole or not at all (DESIGN.md "Errors"): write to a temporary sibling that
// keeps the target's extension (cv::FileStorage and cv::imwrite choose the format from it), then
// rename. A temporary that was never committed is removed.
#include <filesystem>
#include <opencv2/core.hpp>
#include <string_view>

namespace stereoguide {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  // Renames the temporary onto the target; throws Error if the temporary is missing.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

void write_text_atomically(const std::filesystem::path& path, std::string_view text);
// Throws Error when OpenCV cannot encode the image for that extension.
void write_image_atomically(const std::filesystem::path& path, const cv::Mat& image);

// Reads an image or throws Error naming the file (missing, unreadable, not an image).
cv::Mat read_image(const std::filesystem::path& path, int flags = 1 /* cv::IMREAD_COLOR */);

}  // namespace stereoguide
