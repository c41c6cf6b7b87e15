#include "stereoguide/robot/active_stereo_head.hpp"

namespace stereoguide::robot {

namespace {
std::vector<ImagePatch> crop(const cv::Mat& image, const std::vector<cv::Rect>& rects) {
  std::vector<ImagePatch> patches;
  patches.reserve(rects.size());
  const cv::Rect full(0, 0, image.cols, image.rows);
  for (const cv::Rect& r : rects) {
    const cv::Rect clipped = r & full;
    patches.push_back({clipped, clipped.area() > 0 ? image(clipped).clone() : cv::Mat()});
  }
  return patches;
}
}  // namespace

StereoPatches ActiveStereoHead::capture_patches(const std::vector<cv::Rect>& left_rects,
                                                const std::vector<cv::Rect>& right_rects) {
  const auto [left, right] = capture();
  return {crop(left, left_rects), crop(right, right_rects)};
}

}  // namespace stereoguide::robot
