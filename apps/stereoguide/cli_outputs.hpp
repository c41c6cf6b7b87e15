#pragma once
// Inputs and outputs shared by the commands. Every file a command writes goes through one
// core/output_files.hpp OutputFiles, declared before any work (checked: not a directory, not a
// disk, not one of the inputs, not another output), staged and committed together at the end:
//
//   OutputFiles outputs;
//   outputs.add_input(args.rig, "--rig");
//   Output& json = add_json_output(outputs, args.json);      // stdout when empty or "-"
//   Output* overlay = add_image_output(outputs, args.overlay, "--overlay");  // null when empty
//   ... work ...
//   if (overlay) overlay->write_image(picture);
//   write_json(json, result);
//   outputs.commit();
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/output_files.hpp"

namespace stereoguide::cli {

// The JSON output: `path`, or stdout when it is empty or "-".
Output& add_json_output(OutputFiles& outputs, const std::string& path,
                        const std::string& option = "--json");
// An image output, or nullptr when `path` is empty (the option was not given).
Output* add_image_output(OutputFiles& outputs, const std::string& path, const std::string& option);
// Pretty-printed, newline-terminated.
void write_json(Output& out, const nlohmann::json& value);
// Every file a `--rig` value names (a file, `A,B`, or the pair files in a folder), declared as
// inputs so no output can overwrite them.
void add_rig_input(OutputFiles& outputs, const std::string& rig_spec);
// The stereo pair and rig of read_floor_stereo_input, declared as inputs.
void add_stereo_inputs(OutputFiles& outputs, const std::string& rig_path,
                       const std::string& left_path, const std::string& right_path);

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

// Throws Error (naming the rig file's ground_plane) when the rig has no ground plane.
void check_floor_rig(const StereoRig& rig, const std::string& rig_path);

// The Error for a greyscale image given to a command that finds things by colour.
Error greyscale_image_error(const std::string& path);

}  // namespace stereoguide::cli
