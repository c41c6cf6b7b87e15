#pragma once
// The crude OpenCV pipeline issue 5 measures against (docs/results/ball.md): HSV threshold
// (cv::inRange) of the whole image, the largest external contour's centroid from its moments in
// each image, undistort, triangulate (linear). No sub-pixel edge, no sphere-projection correction.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "stereoguide/ball/color_model.hpp"
#include "stereoguide/camera/stereo_rig.hpp"

namespace stereoguide::ball {

struct CrudeBallEstimate {
  Eigen::Vector2d centroid_left_px, centroid_right_px;
  Eigen::Vector3d p_left;  // metres, left camera frame
};

std::optional<Eigen::Vector2d> largest_blob_centroid(const cv::Mat& bgr, const HsvRange& range);

std::optional<CrudeBallEstimate> crude_ball_baseline(const StereoRig& rig, const cv::Mat& left_bgr,
                                                     const cv::Mat& right_bgr,
                                                     const HsvRange& range = {});

}  // namespace stereoguide::ball
