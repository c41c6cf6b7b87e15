#pragma once
// Reading a user's structured file (a rig, a scene, a moves list) without trusting it
// (docs/reliability.md). Parsers recurse once per nesting level — OpenCV's FileStorage and
// yaml-cpp both crash on a 50 000-deep nested file — and FileStorage narrows integers to 32 bits
// (4294967936 reads as 640), reads a leading 0 as octal (0640 reads as 416), keeps a repeated
// key silently (the first wins) and saturates matrix data to their `dt` (fx 600 in a `dt: u`
// matrix reads as 255). So:
//
//  1. read_document_text(): a regular, readable file of at most `max_bytes`, as text, with the
//     OS's reason on failure ("Permission denied"), never a parser's guess;
//  2. check_document_bounds(): nesting depth (YAML indentation and `- ` items, `[`/`{` in YAML
//     and JSON, XML elements) at most `max_depth`, before any parser sees the text. It knows
//     nothing of FileStorage: readers of other formats (yaml-cpp for ROS camera_info or Kalibr)
//     call it on their text too;
//  3. for FileStorage: parse_file_storage() refuses a NUL byte, YAML that is not one document
//     whose root starts at column 0 (OpenCV 4.6's parser loops forever on some such texts),
//     integer literals outside 32 bits (checked as
//     64-bit numbers, before any narrowing) and decimal integers with a leading zero, parses, and
//     refuses a key given twice in any map; read_file_storage_matrix() reads a matrix's data
//     itself and converts it to double only when that is exact for its `dt`.
//
// Every error names the file and the key (`rig.yaml:image_width`) or the line.
#include <cstddef>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>

namespace stereoguide {

struct DocumentLimits {
  // A rig file is a few kilobytes, a scene file with hundreds of objects a few hundred.
  std::size_t max_bytes = std::size_t{4} << 20;
  // A rig nests 2 levels, a scene 4, a Kalibr camchain 4.
  int max_depth = 64;
};

// The whole file as text. Throws Error (where: the file): not found, not a regular file, not
// readable (the OS's reason), larger than limits.max_bytes.
std::string read_document_text(const std::filesystem::path& path,
                               const DocumentLimits& limits = {});

// Throws Error (where: `file` and the line) when `text` is larger than limits.max_bytes or nests
// deeper than limits.max_depth. Comments and quoted strings do not count.
void check_document_bounds(std::string_view text, const std::string& file,
                           const DocumentLimits& limits = {});

// The nesting depth check_document_bounds() measures (for tests and for other readers' messages).
int document_depth(std::string_view text);

// FileStorage (YAML, JSON or XML, detected from the text) parsed from a checked text: one YAML
// document rooted at column 0, no NUL byte, integer literals within 32 bits and without a leading
// zero, then no key repeated in any map. Throws Error naming `file` and the key; a parse error
// keeps OpenCV's message.
cv::FileStorage parse_file_storage(const std::string& text, const std::string& file);

// read_document_text + check_document_bounds + parse_file_storage.
cv::FileStorage open_file_storage(const std::filesystem::path& path,
                                  const DocumentLimits& limits = {});

// A matrix node as CV_64F, one channel: an `!!opencv-matrix` map (rows, cols, dt, data) or a
// plain list of numbers (1×N). The data are read as written, never through `dt`: an integer
// `dt` (u, c, w, s, i) accepts only integers within its range, `f` only values within float
// range, `d` any; every value must be finite. Throws Error (where: `where`) otherwise.
cv::Mat read_file_storage_matrix(const cv::FileNode& node, const std::string& where);

}  // namespace stereoguide
