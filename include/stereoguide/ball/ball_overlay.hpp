#pragma once
// Annotated left image for `stereoguide ball --overlay-dir`: the fitted silhouette ellipse (green),
// its sub-pixel edge points, the projection of the fitted sphere centre (cross), the filter's
// prediction when coasting (yellow circle), and a status line.
#include <opencv2/core.hpp>

#include "stereoguide/ball/stereo_ball_tracker.hpp"

namespace stereoguide::ball {

cv::Mat draw_ball_overlay(const cv::Mat& left_bgr, const BallFrame& frame, const StereoRig& rig,
                          std::optional<double> track_radius_m);

}  // namespace stereoguide::ball
