#pragma once
// Every form of `--rig` a command accepts, detected from the files' content (docs/rig-file.md
// "Other formats"), and the forms `stereoguide rig --export` writes. One loader, load_rig(), for
// every command, so each accepts every format the same way.
//
//   stereoguide rig file        one cv::FileStorage file (rig_file.hpp)
//   OpenCV stereo_calib         intrinsics.yml + extrinsics.yml: one of them (the other is found
//                               beside it), `intrinsics.yml,extrinsics.yml`, or their folder
//   ROS camera_info pair        `left.yaml,right.yaml` (left first) or the folder holding
//                               left.yaml and right.yaml (ros_camera_info.hpp)
//   Kalibr camchain             one file with cam0 and cam1 (kalibr_camchain.hpp)
#include <filesystem>
#include <string>
#include <vector>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide {

enum class RigFormat { stereoguide, opencv_stereo_calib, ros_camera_info, kalibr_camchain };

// "stereoguide", "opencv", "ros", "kalibr": the names `--export` takes and `rig` prints.
const char* to_string(RigFormat format);

// The formats in words, for error messages ("accepted: ...").
std::string accepted_rig_formats();

// Where a `--rig` value's rig comes from: its format and the files it reads (in order: left
// before right, intrinsics before extrinsics).
struct RigSource {
  RigFormat format = RigFormat::stereoguide;
  std::vector<std::filesystem::path> files;
};

// Finds the format of `spec` (a file, `A,B`, or a folder) from the files' content. Throws Error
// (where: `spec`) for a missing file, an unknown or ambiguous content (the message lists the
// accepted formats), a single ROS camera_info file (a pair is needed), or two files that do not
// form a pair.
RigSource locate_rig(const std::string& spec);

// locate_rig + the format's reader: the one function every command uses to load `--rig`.
StereoRig load_rig(const std::string& spec);

// One file of an export: `name` inside the export folder, or empty for the single-file formats
// (the file is then the path given).
struct RigExportFile {
  std::string name;
  std::string text;
};

// `rig` in `format` (not stereoguide: that is rig_file_text). The ROS and OpenCV forms carry a
// rectification: the rig's own, else rectify_stereo_rig()'s with alpha 0. Throws Error (where:
// `where`) when the rig cannot be written in that format (no image size; radtan's four
// coefficients for Kalibr).
std::vector<RigExportFile> rig_export_files(const StereoRig& rig, RigFormat format,
                                            const std::string& where);

}  // namespace stereoguide
