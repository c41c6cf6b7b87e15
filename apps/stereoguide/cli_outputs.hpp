#pragma once
// Inputs and outputs of the commands that read a stereo pair and write several files (`stairs`,
// `obstacles`: --json and --overlay). DESIGN.md "Errors": never a partial output file — each
// output is checked before any work (its directory exists, it is not a directory; for an image,
// OpenCV can encode its extension), written to a temporary, and all are renamed at the end.
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/atomic_file.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::cli {

// nullptr when `path` is empty (or "-" for JSON: stdout). Throws Error naming `option`.
std::unique_ptr<AtomicFile> pending_output(const std::string& path, const std::string& option,
                                           bool image);
void write_pending_image(const AtomicFile& file, const cv::Mat& image);
// Writes `value` to `json` (stdout when null), then renames the overlay and the JSON into place.
void commit_outputs(const nlohmann::json& value, AtomicFile* overlay, AtomicFile* json);

// An image file as 8-bit BGR (any bit depth; alpha dropped; a greyscale file converted, and
// `greyscale` set, so a command that needs colour can refuse it after its other checks).
cv::Mat read_bgr_image(const std::string& path, bool& greyscale);
// The rig (it must have a ground plane) and a stereo pair for the commands that measure against
// the floor (`stairs`, `obstacles`), as 8-bit BGR; the sizes checked against each other and the
// rig. `greyscale_path` names a greyscale input (empty when both are colour).
struct FloorStereoInput {
  StereoRig rig;
  cv::Mat left, right;
  std::string greyscale_path;
};
FloorStereoInput read_floor_stereo_input(const std::string& rig_path, const std::string& left_path,
                                         const std::string& right_path);

// The Error for a greyscale image given to a command that finds things by colour.
Error greyscale_image_error(const std::string& path);

}  // namespace stereoguide::cli
