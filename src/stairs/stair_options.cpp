#include "stereoguide/stairs/stair_options.hpp"

#include <sstream>

#include "stereoguide/core/error.hpp"

namespace stereoguide::stairs {

namespace {
std::string text(const cv::Scalar& hsv) {
  std::ostringstream s;
  s << hsv[0] << "," << hsv[1] << "," << hsv[2];
  return s.str();
}
}  // namespace

void validate_colour_range(const cv::Scalar& low, const cv::Scalar& high,
                           const std::string& where) {
  for (const cv::Scalar& b : {low, high})
    if (!(b[0] >= 0 && b[0] <= 180 && b[1] >= 0 && b[1] <= 255 && b[2] >= 0 && b[2] <= 255))
      throw Error(
          "out of range: H must be in 0–180, S and V in 0–255 (OpenCV HSV), got '" + text(b) + "'",
          where);
  if (low[1] > high[1] || low[2] > high[2])
    throw Error("the low S and V bounds must not exceed the high ones (only H may wrap through 0)",
                where);
  if (low[0] > high[0] && 180 - low[0] + high[0] > 90)
    throw Error(
        "the low H bound is above the high one and the range through 0 would span more than half "
        "the hue circle (OpenCV H 0–180): swapped bounds?",
        where);
}

}  // namespace stereoguide::stairs
