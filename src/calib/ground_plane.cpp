#include "stereoguide/calib/ground_plane.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/opencv_pose.hpp"
#include "stereoguide/geometry/poses.hpp"
#include "stereoguide/geometry/triangulation.hpp"

namespace stereoguide::calib {

namespace {

// Board frame: z into the board (scene.hpp / OpenCV object frame), so for a board lying face up
// the floor normal toward the camera is −z_board. Plane through the board origin t.
GroundPlane plane_of_board(const Eigen::Isometry3d& T_cam_board) {
  GroundPlane g;
  g.normal_left = -T_cam_board.linear().col(2);
  g.d_m = -g.normal_left.dot(T_cam_board.translation());
  if (g.d_m < 0) {  // make n point toward the camera (the camera origin is on the positive side)
    g.normal_left = -g.normal_left;
    g.d_m = -g.d_m;
  }
  return g;
}

std::optional<Eigen::Isometry3d> board_pose(const cv::Mat& image, const BrownCamera& cam,
                                            const BoardSpec& board, double* rms_px,
                                            std::vector<cv::Point2f>* corners_out) {
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else
    gray = image;
  // A board on the floor is far and foreshortened: its corners are often < 24 px apart.
  const auto corners = detect_chessboard(gray, board, SubpixWindow::adaptive);
  if (!corners) return std::nullopt;
  *corners_out = *corners;
  const auto obj = board.object_points();
  cv::Mat rvec, tvec;
  cv::solvePnP(obj, *corners, cam.camera_matrix(), cam.dist_coeffs(), rvec, tvec, false,
               cv::SOLVEPNP_ITERATIVE);
  std::vector<cv::Point2f> reproj;
  cv::projectPoints(obj, rvec, tvec, cam.camera_matrix(), cam.dist_coeffs(), reproj);
  double ss = 0;
  for (size_t i = 0; i < reproj.size(); ++i) {
    const cv::Point2f e = reproj[i] - (*corners)[i];
    ss += e.dot(e);
  }
  *rms_px = std::sqrt(ss / static_cast<double>(reproj.size()));
  return isometry_from_opencv(rvec, tvec);
}

}  // namespace

double plane_normal_angle_deg(const GroundPlane& a, const GroundPlane& b) {
  return std::acos(std::clamp(a.normal_left.dot(b.normal_left), -1.0, 1.0)) * 180 / kPi;
}

Result<BoardGround> ground_from_board(const StereoRig& rig, const cv::Mat& left,
                                      const cv::Mat& right, const BoardSpec& board,
                                      const BoardGroundOptions& options) {
  BoardGround out;
  std::vector<cv::Point2f> q_left, q_right;
  const auto T_left_board = board_pose(left, rig.left, board, &out.rms_left_px, &q_left);
  const auto T_right_board = board_pose(right, rig.right, board, &out.rms_right_px, &q_right);
  if (!T_left_board || !T_right_board) {
    return Failure{FailureKind::not_found, std::string("board ") + std::to_string(board.cols) +
                                               "x" + std::to_string(board.rows) +
                                               " not found in the " +
                                               (!T_left_board && !T_right_board ? "left and right"
                                                : !T_left_board                 ? "left"
                                                                                : "right") +
                                               " image"};
  }
  // The square as the rig measures it: solvePnP takes --square on trust, so a wrong one scales the
  // plane's distance (d halves for a square given half its size) while both cameras still agree
  // (their baseline is nearly parallel to the floor). Triangulated corners carry the rig's scale.
  align_corner_order(q_left, q_right, board);
  std::vector<std::optional<Eigen::Vector3d>> p_left(q_left.size());
  for (size_t k = 0; k < q_left.size(); ++k) {
    const auto p = triangulate_linear(rig, Eigen::Vector2d(q_left[k].x, q_left[k].y),
                                      Eigen::Vector2d(q_right[k].x, q_right[k].y));
    if (p) p_left[k] = p->p_left;
  }
  // The scale of one similarity fit of the board grid (in squares) to the triangulated corners:
  // not the median of adjacent-corner distances, which depth noise at a grazing view biases up
  // (+2 % at 2 m with the true rig, against −0.7 % for the fit).
  std::vector<Eigen::Vector3d> grid_sq, measured;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      if (const auto& p = p_left[static_cast<size_t>(r * board.cols + c)]) {
        grid_sq.emplace_back(c, r, 0);
        measured.push_back(*p);
      }
  if (grid_sq.size() >= 4) {
    Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(grid_sq.size())), dst(3, src.cols());
    for (Eigen::Index i = 0; i < src.cols(); ++i) {
      src.col(i) = grid_sq[static_cast<size_t>(i)];
      dst.col(i) = measured[static_cast<size_t>(i)];
    }
    const Eigen::Matrix4d T = Eigen::umeyama(src, dst, true);
    out.stereo_square_m = T.block<3, 1>(0, 0).norm();
    if (!(std::abs(*out.stereo_square_m / board.square_m - 1) <= options.max_square_scale_error)) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "the board's squares measure %.4f m by stereo triangulation with this rig, "
                    "but the square size given is %.4f m: wrong --square (or --board), or the "
                    "rig's baseline or extrinsics are wrong",
                    *out.stereo_square_m, board.square_m);
      return Failure{FailureKind::rejected, std::string(buf)};
    }
  }
  out.plane_left_only = plane_of_board(*T_left_board);
  out.plane_right_only = plane_of_board(rig.T_left_right() * *T_right_board);
  out.normal_angle_deg = plane_normal_angle_deg(out.plane_left_only, out.plane_right_only);
  out.offset_difference_m = out.plane_right_only.d_m - out.plane_left_only.d_m;
  out.plane.normal_left =
      (out.plane_left_only.normal_left + out.plane_right_only.normal_left).normalized();
  out.plane.d_m = 0.5 * (out.plane_left_only.d_m + out.plane_right_only.d_m);
  out.consistent = out.normal_angle_deg <= options.max_normal_angle_deg &&
                   std::abs(out.offset_difference_m) <= options.max_offset_difference_m;
  return out;
}

GroundPlane ground_from_kinematics(double height_m, double pitch_down_rad, double roll_rad) {
  SG_EXPECTS(height_m > 0);
  // p_world = R p_cam + (0, 0, h): height above the floor z_world = e_zᵀR p_cam + h, so the plane
  // in the camera frame has n = Rᵀ e_z (pointing up, toward the camera) and d = h.
  const Eigen::Isometry3d T_world_camera =
      T_world_camera_from_angles(Eigen::Vector3d(0, 0, height_m), 0.0, pitch_down_rad, roll_rad);
  GroundPlane g;
  g.normal_left = T_world_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  g.d_m = height_m;
  return g;
}

}  // namespace stereoguide::calib
