#pragma once
// One frame-source layer for every perception command (docs/cli.md "Sources"): stereo pairs from
// image globs, two video files, two cameras, one side-by-side (or top-bottom) stream, or a
// recording folder in the EuRoC / ASL layout. A pair that cannot be used (an unreadable or corrupt
// file, two sizes that differ) is an item carrying the reason, and the stream goes on; a source
// that fails as a whole (a camera that disappears, a side-by-side frame that cannot be split)
// throws Error. Pairing never shifts: a frame without its partner is dropped and counted.
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/core/result.hpp"
#include "stereoguide/robot/stereo_frame_source.hpp"

namespace stereoguide::stream {

enum class StereoLayout { side_by_side, top_bottom };

// "side-by-side" / "top-bottom"; Error naming `option` for anything else.
StereoLayout parse_stereo_layout(const std::string& text, const std::string& option = "--layout");

// What the command line names: exactly one of (left, right), stereo, recording.
struct SourceSpec {
  std::string left = {},
              right = {};   // image file, quoted glob, video file, camera index or /dev/videoN
  std::string stereo = {};  // one combined stream: a video file, camera index or /dev/videoN
  StereoLayout layout = StereoLayout::side_by_side;
  std::string recording =
      {};  // EuRoC / ASL folder: cam0/data.csv, cam0/data/<ts>.png, same for cam1
  // Recording pairs: left and right timestamps at most this far apart are one pair.
  double pair_tolerance_s = 0.005;
  // The rig's image size: every pair (for a combined stream, each half) must have it.
  std::optional<cv::Size> image_size = std::nullopt;
};

// True when the spec names one stereo pair (two image files, no wildcard): the commands then
// print one JSON object instead of JSON Lines.
bool is_single_pair(const SourceSpec& spec);

// Why a pair cannot be used; the stream goes on.
enum class PairFault {
  unreadable,     // missing, unreadable or corrupt image / frame
  size_mismatch,  // left and right differ, or differ from the rig
};

struct StreamPair {
  int frame = 0;              // 0-based index of the pair in the source
  std::optional<double> t_s;  // the source's timestamp (recording, video position, camera clock)
  Result<robot::StereoFrame, PairFault> images;
  double decode_ms = 0;  // reading and decoding both images
};

class PairStream {
 public:
  virtual ~PairStream() = default;
  // The next pair, nullopt at the end. Throws Error when the source fails as a whole.
  virtual std::optional<StreamPair> next() = 0;
  // Pairs in the source when known in advance.
  virtual std::optional<int> size() const = 0;
  // True for cameras (a live source: time from the clock, no end).
  virtual bool live() const { return false; }
  // What the user should know about the pairing (unmatched frames, a shorter video), for stderr.
  virtual std::vector<std::string> notes() const { return {}; }
};

// Opens what `spec` names. Throws Error naming the option: none or more than one source given,
// an empty argument, a directory where a file is expected, --left and --right of different kinds
// or naming the same source, a glob matching nothing or a different count on each side, a video
// that cannot be opened, two videos of different frame rates (every pair would be mismatched in
// time), a camera that cannot be opened, a recording without its data.csv.
// Two videos of different lengths: the stream stops at the shorter, with a note.
std::unique_ptr<PairStream> open_pair_stream(const SourceSpec& spec);

}  // namespace stereoguide::stream
