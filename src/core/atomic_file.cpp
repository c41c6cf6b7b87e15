#include "stereoguide/core/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <system_error>

#include "stereoguide/core/error.hpp"

namespace stereoguide {

namespace fs = std::filesystem;

namespace {
fs::path temp_sibling(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Appending piecewise sidesteps GCC 12's false -Wrestrict on chained operator+ of strings.
  std::string name(1, '.');
  name.append(target.stem().string());
  name.append(".tmp");
  name.append(std::to_string(::getpid()));
  name.push_back('_');
  name.append(std::to_string(counter++));
  name.append(target.extension().string());
  return target.parent_path() / name;
}
}  // namespace

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)), temp_(temp_sibling(target_)) {
  const fs::path dir = target_.parent_path();
  if (!dir.empty() && !fs::is_directory(dir)) {
    throw Error("output directory does not exist", dir.string());
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove(temp_, ignored);
  }
}

void AtomicFile::commit() {
  std::error_code ec;
  if (!fs::exists(temp_)) throw Error("nothing was written", target_.string());
  fs::rename(temp_, target_, ec);
  if (ec) throw Error("cannot write file: " + ec.message(), target_.string());
  committed_ = true;
}

void write_text_atomically(const fs::path& path, std::string_view text) {
  AtomicFile file(path);
  {
    std::ofstream out(file.temp_path(), std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) throw Error("cannot write file", path.string());
  }
  file.commit();
}

void write_image_atomically(const fs::path& path, const cv::Mat& image) {
  AtomicFile file(path);
  bool ok = false;
  try {
    ok = cv::imwrite(file.temp_path().string(), image);
  } catch (const cv::Exception& e) {
    throw Error(std::string("cannot encode image: ") + e.what(), path.string());
  }
  if (!ok) throw Error("cannot encode image (unsupported extension?)", path.string());
  file.commit();
}

cv::Mat read_image(const fs::path& path, int flags) {
  if (!fs::exists(path)) throw Error("image file not found", path.string());
  cv::Mat image = cv::imread(path.string(), flags);
  if (image.empty()) throw Error("cannot decode image (corrupt or not an image)", path.string());
  return image;
}

}  // namespace stereoguide
