#include "stereoguide/robot/stereo_frame_source.hpp"

#include <algorithm>

#include "stereoguide/core/error.hpp"
#include "stereoguide/core/file_glob.hpp"
#include "stereoguide/core/image_file.hpp"
#include "stereoguide/core/natural_order.hpp"

namespace stereoguide::robot {

std::vector<std::filesystem::path> glob_files(const std::string& pattern,
                                              const std::string& where) {
  return match_files(pattern, where);  // POSIX glob(3), natural order (core/file_glob.hpp)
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
