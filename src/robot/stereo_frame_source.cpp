#include "stereoguide/robot/stereo_frame_source.hpp"

#include <algorithm>

#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/natural_order.hpp"

namespace stereoguide::robot {
namespace {

// Shell-style match of `*` and `?` (no character classes).
bool wildcard_match(const std::string& pattern, const std::string& name) {
  std::size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p, ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

}  // namespace

std::vector<std::filesystem::path> glob_files(const std::string& pattern,
                                              const std::string& where) {
  namespace fs = std::filesystem;
  const fs::path path(pattern);
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const std::string name = path.filename().string();
  if (dir.string().find_first_of("*?") != std::string::npos)
    throw Error("wildcards are only supported in the file name, not in directories: " + pattern,
                where);
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error("directory does not exist: " + dir.string(), where);
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && wildcard_match(name, entry.path().filename().string()))
      out.push_back(entry.path());
  }
  if (out.empty()) throw Error("no file matches " + pattern, where);
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });
  return out;
}

void check_stereo_frame(const StereoFrame& f) {
  if (f.left.size() != f.right.size() || f.left.type() != f.right.type())
    throw Error("left and right frames differ in size (" + std::to_string(f.left.cols) + "x" +
                    std::to_string(f.left.rows) + " vs " + std::to_string(f.right.cols) + "x" +
                    std::to_string(f.right.rows) + ")",
                f.left_name + " / " + f.right_name + " (frame " + std::to_string(f.index) + ")");
}

ImageSequenceStereoSource::ImageSequenceStereoSource(const std::string& left_pattern,
                                                     const std::string& right_pattern, double fps)
    : left_(glob_files(left_pattern, "--left")),
      right_(glob_files(right_pattern, "--right")),
      fps_(fps) {
  if (!(fps > 0)) throw Error("frame rate must be positive", "--fps");
  if (left_.size() != right_.size())
    throw Error("left and right patterns match different numbers of files (" +
                    std::to_string(left_.size()) + " vs " + std::to_string(right_.size()) + ")",
                left_pattern + " / " + right_pattern);
}

std::optional<StereoFrame> ImageSequenceStereoSource::next() {
  if (next_ >= left_.size()) return std::nullopt;
  StereoFrame f;
  f.index = static_cast<int>(next_);
  f.time_s = static_cast<double>(next_) / fps_;
  f.left_name = left_[next_].string();
  f.right_name = right_[next_].string();
  f.left = read_image(left_[next_]);
  f.right = read_image(right_[next_]);
  ++next_;
  check_stereo_frame(f);
  return f;
}

}  // namespace stereoguide::robot
