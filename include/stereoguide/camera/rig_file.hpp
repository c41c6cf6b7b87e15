#pragma once
// Rig files (DESIGN.md "Files"): OpenCV FileStorage YAML with image_width, image_height, M1, D1,
// M2, D2, R, T and optional ground_plane [nx ny nz d]. OpenCV's stereo_calib sample writes the same
// keys split over intrinsics.yml (M1 D1 M2 D2) and extrinsics.yml (R T ...); both are accepted.
#include <filesystem>
#include <string>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide {

// Reads and validates a rig file (format: docs/rig-file.md). Throws Error whose where() is
// "<file>:<key>" on: missing key, wrong matrix shape, non-finite value, R not a rotation
// (‖RᵀR − I‖∞ ≤ 1e-6, |det R − 1| ≤ 1e-6), zero baseline (|T| ≤ 1e-9), non-positive focal
// length, camera matrix with skew, ground normal not unit (| |n| − 1 | ≤ 1e-6), ground d ≤ 0,
// image size not a positive integer; and naming the file on a missing or unparsable file.
// Optional R1 R2 P1 P2 Q (all five) become the rig's rectification. Commands load `--rig`
// through load_rig() (rig_formats.hpp), which also takes the ROS and Kalibr forms.
// A file without image size and R/T but with M1 is OpenCV stereo_calib's intrinsics.yml: its
// sibling extrinsics.yml (same folder; "intrinsics" → "extrinsics" in the name) is read too, and
// the other way round for an extrinsics.yml.
StereoRig read_rig_file(const std::filesystem::path& path);

// OpenCV stereo_calib's pair of files, accepted as the sample writes them: intrinsics.yml with
// M1 D1 M2 D2 (D with 14 coefficients under CALIB_RATIONAL_MODEL: the zero thin-prism/tilt tail
// is dropped), extrinsics.yml with R T R1 R2 P1 P2 Q (R1..Q become the rig's rectification;
// an optional ground_plane is read too). stereo_calib writes
// no image size: unless image_width/image_height were added to intrinsics.yml, both cameras get
// width = height = 0 ("unknown"; BrownCamera::contains is then false everywhere). T is in the
// unit of the square size given to stereo_calib (its -s option): give it in metres.
StereoRig read_opencv_stereo_calib(const std::filesystem::path& intrinsics,
                                   const std::filesystem::path& extrinsics);

// The rig file's text (cv::FileStorage written to memory): `extension` picks the format (".json",
// ".xml", ".yml"; anything else, a device or `-` included, YAML). Throws Error (where: `where`)
// if the rig is invalid or has no image size (a rig file always carries one). A command writes
// it through its core/output_files.hpp OutputFiles: `out.write(rig_file_text(rig, out.extension(),
// out.path().given))`.
std::string rig_file_text(const StereoRig& rig, const std::string& extension,
                          const std::string& where);

// rig_file_text written through the output layer on its own (write_file): checked, atomic.
void write_rig_file(const std::filesystem::path& path, const StereoRig& rig);

// OpenCV stereo_calib's two files for `rig` (cv::FileStorage YAML, as the sample writes them):
// intrinsics.yml with M1 D1 M2 D2 (and image_width/image_height when known, which
// read_opencv_stereo_calib reads back), extrinsics.yml with R T R1 R2 P1 P2 Q (`rectification`)
// and, when the rig has one, ground_plane. Throws Error (where: `where`) for an invalid rig.
struct OpenCvStereoCalibTexts {
  std::string intrinsics;
  std::string extrinsics;
};
OpenCvStereoCalibTexts opencv_stereo_calib_texts(const StereoRig& rig,
                                                 const StereoRectification& rectification,
                                                 const std::string& where);

// The checks read_rig_file applies, for rigs built in code; errors' where() is "<where>:<key>"
// with the rig-file key (M1, D1, M2, D2, R, T, ground_plane, image_width). An image size of 0x0
// (unknown) is allowed here.
void validate_rig(const StereoRig& rig, const std::string& where);

}  // namespace stereoguide
