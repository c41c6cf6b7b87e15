#pragma once
// Stereo rectification of a rig: cv::stereoRectify with CALIB_ZERO_DISPARITY (both rectified
// principal points equal), and the way back from a rectification (R1 R2 P1 P2) to the rig's (R, T),
// which ROS camera_info pairs need (they carry R and T only through their rectification).
// Conventions: stereo_rig.hpp (StereoRectification), docs/rig-file.md.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide {

struct RectifyOptions {
  // cv::stereoRectify's free scaling: 0 keeps only valid pixels in the rectified images (ROS
  // camera_calibration's default), 1 keeps every source pixel (black borders), in between scales.
  double alpha = 0;
};

// The rig's rectification, computed by cv::stereoRectify for its image size (which must be known;
// Error naming `where` otherwise, and for an alpha outside [0, 1]).
StereoRectification rectify_stereo_rig(const StereoRig& rig, const RectifyOptions& options,
                                       const std::string& where);

// Q of a rectification given by R1 R2 P1 P2, as cv::stereoRectify builds it: for a horizontal rig
// (|t_x| ≥ |t_y|, t = K'⁻¹·P2(:,3))
//   Q = [1 0 0 −cx1; 0 1 0 −cy1; 0 0 0 f'; 0 0 −1/t_x (cx1 − cx2)/t_x]
// and the same with y for a vertical one.
Eigen::Matrix4d disparity_to_depth(const Eigen::Matrix<double, 3, 4>& P1,
                                   const Eigen::Matrix<double, 3, 4>& P2);

// (R, T) of the rig a rectification came from: the rectified right camera sits at −t in the common
// frame (P2 = K'[I | t], t = K'⁻¹·P2(:,3)), so X_right = R2ᵀ(R1·X_left + t), i.e.
//   R = R2ᵀ·R1 (made exactly orthonormal: the nearest rotation),   T = R2ᵀ·t.
// R1 and R2 must be rotations to 1e-4 (ROS camera_calibration writes 5 decimals).
// P1's last column must be zero (the left camera is the reference). Throws Error (where: `where`
// and the matrix: "rectification_matrix", "projection_matrix") when R1 or R2 is not a rotation,
// P1 has an offset, P2 has none (not a stereo pair) or K' is singular.
Eigen::Isometry3d T_right_left_from_rectification(const StereoRectification& rectification,
                                                  const std::string& left_where,
                                                  const std::string& right_where);

// cv::initUndistortRectifyMap for both cameras (CV_32FC1 maps of the rig's image size): the
// rectified image of camera i at pixel q samples the raw image at map_x_i(q), map_y_i(q).
struct RectificationMaps {
  cv::Mat left_x, left_y, right_x, right_y;
};
RectificationMaps rectification_maps(const StereoRig& rig,
                                     const StereoRectification& rectification);

// Both images remapped (bilinear, black outside the source). Throws Error (where: `where`) when an
// image's size differs from the maps'.
struct RectifiedImages {
  cv::Mat left, right;
};
RectifiedImages rectify_images(const RectificationMaps& maps, const cv::Mat& left,
                               const cv::Mat& right, const std::string& where);

// A raw pixel of the left (right) camera in the rectified left (right) image: undistorted, rotated
// by R1 (R2), projected by P1 (P2). nullopt where the camera model cannot be inverted.
std::optional<Eigen::Vector2d> rectified_left_pixel(const StereoRig& rig,
                                                    const StereoRectification& rectification,
                                                    const Eigen::Vector2d& q_left_px);
std::optional<Eigen::Vector2d> rectified_right_pixel(const StereoRig& rig,
                                                     const StereoRectification& rectification,
                                                     const Eigen::Vector2d& q_right_px);

}  // namespace stereoguide
