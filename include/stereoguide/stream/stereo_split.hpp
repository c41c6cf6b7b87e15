#pragma once
// One frame holding both views (USB stereo heads): left | right side by side, or left above
// right.
#include <opencv2/core.hpp>
#include <optional>
#include <utility>

#include "stereoguide/stream/pair_stream.hpp"

namespace stereoguide::stream {

// The two views (copies). Throws Error (where: `where`) when the split dimension is odd, or when
// `image_size` is given and a half does not have it.
std::pair<cv::Mat, cv::Mat> split_stereo_frame(const cv::Mat& combined, StereoLayout layout,
                                               const std::optional<cv::Size>& image_size,
                                               const std::string& where);

}  // namespace stereoguide::stream
