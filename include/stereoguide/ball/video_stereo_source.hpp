#pragma once
// Stereo frames from two cv::VideoCapture streams: two video files, or two camera indices
// (robot/stereo_frame_source.hpp). Lives in `ball` because this module links opencv_videoio.
#include <chrono>
#include <opencv2/videoio.hpp>
#include <string>

#include "stereoguide/robot/stereo_frame_source.hpp"

namespace stereoguide::ball {

class VideoStereoSource final : public robot::StereoFrameSource {
 public:
  // Two files. Throws Error if either cannot be opened, or if both report a frame count and the
  // counts differ (videos of different lengths). Time = frame / fps (the file's, or 30).
  static VideoStereoSource open_files(const std::string& left_path, const std::string& right_path);
  // Two cameras by index; time from the steady clock.
  static VideoStereoSource open_cameras(int left_index, int right_index);

  std::optional<robot::StereoFrame> next() override;
  std::optional<int> size() const override;

 private:
  VideoStereoSource(cv::VideoCapture left, cv::VideoCapture right, std::string left_name,
                    std::string right_name, bool live);
  cv::VideoCapture left_, right_;
  std::string left_name_, right_name_;
  bool live_ = false;
  double fps_ = 30;
  int next_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// What a `--left`/`--right` argument names: all digits → camera index; a wildcard or an image
// extension → image sequence (glob, natural order: l_2 before l_10); anything else → video file.
// Throws Error (naming the option) when an argument is empty or a directory, when the two name
// the same source, or when their kinds differ.
std::unique_ptr<robot::StereoFrameSource> open_stereo_source(const std::string& left,
                                                             const std::string& right, double fps);

}  // namespace stereoguide::ball
