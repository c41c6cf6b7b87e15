#pragma once
// Drawing what the stair detector found (stairs/stair_detector.hpp) onto the left image.
#include <opencv2/core.hpp>

namespace stereoguide::stairs {

struct StairObservation;

// The left image with the candidate region, family lines, baseline, end points and measurements
// (or the reason nothing was found).
cv::Mat draw_stair_overlay(const cv::Mat& left_bgr, const StairObservation& obs);

}  // namespace stereoguide::stairs
