#pragma once
// OpenCV's video backends log every failed attempt (GStreamer, CV_IMAGES, V4L2: a dozen lines)
// before isOpened() says no; our own error names the problem, so they are silenced while a source
// opens. Scoped: the previous level is restored on destruction.
#include <opencv2/core/utils/logger.hpp>

namespace stereoguide {

class QuietOpenCvLog {
 public:
  QuietOpenCvLog()
      : previous_(cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT)) {}
  ~QuietOpenCvLog() { cv::utils::logging::setLogLevel(previous_); }
  QuietOpenCvLog(const QuietOpenCvLog&) = delete;
  QuietOpenCvLog& operator=(const QuietOpenCvLog&) = delete;

 private:
  cv::utils::logging::LogLevel previous_;
};

}  // namespace stereoguide
