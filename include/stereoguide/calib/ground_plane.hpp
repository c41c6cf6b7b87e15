#pragma once
// The floor plane in the left camera frame (docs/conventions.md: n · X + d = 0, |n| = 1, n from
// the floor toward the camera, d = camera height), from a chessboard lying on the floor or from the
// head's kinematics (issue 3, "Ground plane"; METHODS A3 uses it).
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "stereoguide/calib/chessboard.hpp"
#include "stereoguide/camera/stereo_rig.hpp"
#include "stereoguide/core/result.hpp"

namespace stereoguide::calib {

struct BoardGroundOptions {
  double max_normal_angle_deg = 2.0;  // left vs right plane: beyond this the rig and board disagree
  double max_offset_difference_m = 0.02;
  // |stereo-triangulated square / given square − 1| above this: the square size (or the rig) is
  // wrong, an expected failure (rendered boards at 0.5–1.2 m, 0.09 m baseline: within 0.6 %; a
  // square given 4 % too small put the plane 5 cm too near).
  double max_square_scale_error = 0.05;
};

struct BoardGround {
  GroundPlane plane;             // mean of the two cameras' planes, in the left frame
  GroundPlane plane_left_only;   // from solvePnP in the left camera
  GroundPlane plane_right_only;  // from solvePnP in the right camera, mapped by T_left_right
  double normal_angle_deg = 0;   // between the two
  double offset_difference_m = 0;
  double rms_left_px = 0, rms_right_px = 0;  // PnP reprojection RMS
  std::optional<double> stereo_square_m;     // median adjacent-corner distance, triangulated
  bool consistent = false;                   // within BoardGroundOptions
};

// Board printed face up on the floor (its corners on the floor plane; board thickness ignored).
// solvePnP (iterative) in each camera with the rig's intrinsics. Expected failures: the board not
// found in a view (not_found), the square size disagreeing with the stereo-triangulated corners
// (rejected).
Result<BoardGround> ground_from_board(const StereoRig& rig, const cv::Mat& left,
                                      const cv::Mat& right, const BoardSpec& board,
                                      const BoardGroundOptions& options = {});

// From the head's kinematics: the left camera `height_m` above the floor, pitched down by
// `pitch_down_rad` (optical axis below the horizon), rolled by `roll_rad` about the optical axis
// (clockwise in the image positive), as geometry/poses.hpp T_world_camera_from_angles builds it.
GroundPlane ground_from_kinematics(double height_m, double pitch_down_rad, double roll_rad = 0);

// Angle between two planes' normals (deg) and the difference of their offsets (m).
double plane_normal_angle_deg(const GroundPlane& a, const GroundPlane& b);

}  // namespace stereoguide::calib
