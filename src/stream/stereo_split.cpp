#include "stereoguide/stream/stereo_split.hpp"

#include "stereoguide/core/error.hpp"

namespace stereoguide::stream {

std::pair<cv::Mat, cv::Mat> split_stereo_frame(const cv::Mat& combined, StereoLayout layout,
                                               const std::optional<cv::Size>& image_size,
                                               const std::string& where) {
  const bool sbs = layout == StereoLayout::side_by_side;
  const int extent = sbs ? combined.cols : combined.rows;
  const auto size_text = [](cv::Size s) {
    return std::to_string(s.width) + "x" + std::to_string(s.height);
  };
  if (combined.empty()) throw Error("empty frame: nothing to split", where);
  if (extent % 2 != 0)
    throw Error(std::string(sbs ? "side-by-side frame width " : "top-bottom frame height ") +
                    std::to_string(extent) +
                    " is odd: it cannot hold two views of one size (wrong --layout?)",
                where);
  const cv::Size half =
      sbs ? cv::Size(combined.cols / 2, combined.rows) : cv::Size(combined.cols, combined.rows / 2);
  if (image_size && half != *image_size)
    throw Error("a " + size_text(combined.size()) + " " + (sbs ? "side-by-side" : "top-bottom") +
                    " frame holds two " + size_text(half) + " views, the rig's images are " +
                    size_text(*image_size) + " (wrong rig or --layout?)",
                where);
  const cv::Rect first(0, 0, half.width, half.height);
  const cv::Rect second = sbs ? cv::Rect(half.width, 0, half.width, half.height)
                              : cv::Rect(0, half.height, half.width, half.height);
  return {combined(first).clone(), combined(second).clone()};
}

}  // namespace stereoguide::stream
