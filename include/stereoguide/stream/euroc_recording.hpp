#pragma once
// A recording in the EuRoC / ASL layout (what `stereoguide record` and `sim render --walk` write):
//
//   DIR/cam0/data.csv        "#timestamp [ns],filename" then one "<ns>,<file>" line per image
//   DIR/cam0/data/<ns>.png   the left images
//   DIR/cam1/...             the right camera, the same way
//
// Left and right images are paired by timestamp (never by position in the list), so a dropped
// frame on one side costs that frame only.
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "stereoguide/core/output_files.hpp"

namespace stereoguide::stream {

struct TimedImage {
  std::int64_t t_ns = 0;
  std::filesystem::path path;  // absolute or relative to the working directory
};

// One camera's data.csv, sorted by time. Throws Error naming the file and line: missing or
// unreadable file, a line that is not `<digits>,<file name>`, a file name with a directory part,
// a timestamp given twice, no image at all.
std::vector<TimedImage> read_euroc_camera(const std::filesystem::path& camera_dir);

struct TimestampPairing {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (left index, right index)
  int unmatched_left = 0, unmatched_right = 0;
};

// Pairs two sorted timestamp lists: l and r are one pair when |l − r| ≤ tolerance_ns; a time
// without a partner within the tolerance is skipped and counted. A tolerance below half the frame
// period makes the pairing unique. Precondition: both lists sorted ascending.
TimestampPairing pair_by_timestamp(const std::vector<std::int64_t>& left_ns,
                                   const std::vector<std::int64_t>& right_ns,
                                   std::int64_t tolerance_ns);

// The text of a camera's data.csv listing `images` (timestamp, file name in data/).
std::string euroc_csv_text(const std::vector<std::pair<std::int64_t, std::string>>& images);

// Writes a recording through a command's OutputFiles (core/output_files.hpp): the folders are
// declared now, each pair's images are staged as they are added (PNG, lossless), the two
// data.csv files on finish(); all of it appears at the command's commit().
class EurocRecordingWriter {
 public:
  EurocRecordingWriter(OutputFiles& outputs, const std::filesystem::path& directory,
                       const std::string& option);
  // Precondition: t_ns increases from call to call.
  void add_pair(std::int64_t t_ns, const cv::Mat& left, const cv::Mat& right);
  void finish();

 private:
  OutputFiles& outputs_;
  std::filesystem::path directory_;
  std::string option_;
  Output *csv_left_, *csv_right_;
  std::vector<std::pair<std::int64_t, std::string>> listed_;
};

}  // namespace stereoguide::stream
