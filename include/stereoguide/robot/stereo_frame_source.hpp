#pragma once
// Robot-facing stereo frame source (DESIGN.md "robot"): what a perception loop reads one frame at
// a time. Implemented here for image files (glob patterns), by ball/video_stereo_source.hpp for
// video files and cameras (cv::VideoCapture), and by the simulator for rendered frames.
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stereoguide::robot {

struct StereoFrame {
  int index = 0;                      // 0-based
  double time_s = 0;                  // capture time (monotonic, seconds from the first frame)
  cv::Mat left, right;                // CV_8UC3 BGR, same size
  std::string left_name, right_name;  // file name / "camera 0" for messages
};

class StereoFrameSource {
 public:
  virtual ~StereoFrameSource() = default;
  // The next frame, or nullopt at the end of the stream. Throws Error on unreadable input or
  // when the left and right frames differ in size (naming the frame).
  virtual std::optional<StereoFrame> next() = 0;
  // Number of frames when known in advance.
  virtual std::optional<int> size() const = 0;
};

// Files matching a glob pattern (`*`, `?` in the file-name part only), in natural order (digit
// runs compare as numbers: l_2.png before l_10.png).
// Throws Error naming `where` if the directory does not exist or nothing matches.
std::vector<std::filesystem::path> glob_files(const std::string& pattern, const std::string& where);

// Left/right image sequences from two glob patterns, paired in that order, time = index / fps.
// Throws Error at construction when either pattern matches nothing or the counts differ.
class ImageSequenceStereoSource final : public StereoFrameSource {
 public:
  ImageSequenceStereoSource(const std::string& left_pattern, const std::string& right_pattern,
                            double fps = 30.0);
  std::optional<StereoFrame> next() override;
  std::optional<int> size() const override { return static_cast<int>(left_.size()); }
  // The matched files, in the order they are read (never empty).
  const std::vector<std::filesystem::path>& left_files() const { return left_; }
  const std::vector<std::filesystem::path>& right_files() const { return right_; }

 private:
  std::vector<std::filesystem::path> left_, right_;
  double fps_;
  std::size_t next_ = 0;
};

// Throws Error naming the frame when the two images differ in size or type.
void check_stereo_frame(const StereoFrame& frame);

}  // namespace stereoguide::robot
