#pragma once
// Colour candidates of the stair detector (stair_detector.hpp step 1): the largest blob of the
// colour mask, exactly the component that the largest-area choice over
// cv::connectedComponentsWithStats (8-connectivity, ties to the lower label) picks, but from runs
// of the rows instead of a label image and statistics of every pixel (about 8× faster on the
// detector's masks; tests/stairs/colour_blob_test.cpp checks the equality).
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace stereoguide::stairs {

struct PixelRun {  // pixels (x0 … x1, y), x1 inclusive
  int y = 0, x0 = 0, x1 = 0;
};

struct Blob {
  int area_px = 0;
  cv::Rect bbox;               // in the mask's pixels
  std::vector<PixelRun> runs;  // the component's pixels, in raster order
};

// The largest 8-connected component of the non-zero pixels of a CV_8U mask; among equal areas the
// one connectedComponentsWithStats numbers first (its labels follow the first 2×2 block of each
// component in block-raster order, OpenCV's Grana/Spaghetti labelling). nullopt if the mask is
// empty.
std::optional<Blob> largest_blob(const cv::Mat& mask);

// Sets dst(run pixel + offset) = 255 for the blob's pixels inside dst (CV_8U).
void paint_blob(const Blob& blob, cv::Mat& dst, const cv::Point& offset);

}  // namespace stereoguide::stairs
