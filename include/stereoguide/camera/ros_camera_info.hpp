#pragma once
// ROS camera_info YAML, one file per camera, as camera_calibration_parsers writes it
// (ros-perception/image_common, camera_calibration_parsers/src/parse_yml.cpp; the same layout
// camera_calibration's stereo calibrator saves as left.yaml / right.yaml):
//
//   image_width: 640
//   image_height: 480
//   camera_name: left
//   camera_matrix: {rows: 3, cols: 3, data: [fx, 0, cx, 0, fy, cy, 0, 0, 1]}
//   distortion_model: plumb_bob            (k1 k2 p1 p2 k3; rational_polynomial: + k4 k5 k6)
//   distortion_coefficients: {rows: 1, cols: 5, data: [...]}
//   rectification_matrix: {rows: 3, cols: 3, data: [...]}    R1 (left) or R2 (right)
//   projection_matrix: {rows: 3, cols: 4, data: [...]}       P1 (left) or P2 (right)
//
// A pair carries the rig's R and T only through its rectification: the right projection is
// K'[I | t] with t = R2·T (Tx = P2(0,3) = −f'·baseline for a right camera to the right), so
// R = R2ᵀ·R1 and T = R2ᵀ·t (stereo_rectification.hpp). Pixel convention and camera frame are
// OpenCV's (docs/conventions.md). A model stereoguide cannot represent (equidistant, the ROS name
// of OpenCV's fisheye) is refused by name. The ground plane, which camera_info has no place for,
// goes in the side key `stereoguide_ground_plane: [nx, ny, nz, d]` of left.yaml (ROS ignores it).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide {

// The two files' text, left then right.
struct RosCameraInfoTexts {
  std::string left;
  std::string right;
};

// Reads a left/right pair. Throws Error naming the file and key for a missing key, a wrong shape,
// an unknown or unsupported distortion model, different image sizes, a left projection with an
// offset or a right one without a baseline, and whatever validate_rig() refuses.
StereoRig read_ros_camera_info_pair(const std::filesystem::path& left,
                                    const std::filesystem::path& right);

// The same from the files' text (`left_file`/`right_file` name them in errors).
StereoRig parse_ros_camera_info_pair(const std::string& left_text, const std::string& left_file,
                                     const std::string& right_text, const std::string& right_file);

// True when the parsed YAML text looks like a camera_info file (has camera_matrix).
bool looks_like_ros_camera_info(const std::string& text, const std::string& file);

// left.yaml and right.yaml of `rig`. Their rectification and projection matrices are the rig's
// rectification, computed with rectify_stereo_rig (alpha 0) when the rig has none. The rig needs
// its image size. Throws Error (where: `where`) otherwise.
RosCameraInfoTexts ros_camera_info_texts(const StereoRig& rig, const std::string& where);

}  // namespace stereoguide
