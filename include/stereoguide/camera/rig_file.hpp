#pragma once
// Rig files (DESIGN.md "Files"): OpenCV FileStorage YAML with image_width, image_height, M1, D1,
// M2, D2, R, T and optional ground_plane [nx ny nz d]. OpenCV's stereo_calib sample writes the same
// keys split over intrinsics.yml (M1 D1 M2 D2) and extrinsics.yml (R T ...); both are accepted.
#include <filesystem>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide {

// Reads and validates a rig file. Throws Error naming the file and key on: missing key, wrong
// matrix shape, non-finite value, R not a rotation (orthonormal within 1e-6, det +1), zero
// baseline, non-positive focal length, ground normal not unit.
// If `path` is an OpenCV intrinsics.yml without R/T, its sibling extrinsics.yml is read too.
StereoRig read_rig_file(const std::filesystem::path& path);

// OpenCV stereo_calib's pair of files.
StereoRig read_opencv_stereo_calib(const std::filesystem::path& intrinsics,
                                   const std::filesystem::path& extrinsics);

// Writes atomically (temporary file, then rename).
void write_rig_file(const std::filesystem::path& path, const StereoRig& rig);

// The checks read_rig_file applies, for rigs built in code; `where` prefixes the key in errors.
void validate_rig(const StereoRig& rig, const std::string& where);

}  // namespace stereoguide
