#include "stereoguide/stairs/contrast_edges.hpp"

#include <algorithm>
#include <array>
#include <opencv2/imgproc.hpp>

#include "stereoguide/stairs/region_undistorter.hpp"

namespace stereoguide::stairs {

namespace {

// Adds the BGR values of pixels a … b (inclusive) of one row to `sum`.
void add_range(const unsigned char* px, int a, int b, std::array<long, 3>& sum) {
  int s0 = 0, s1 = 0, s2 = 0;  // one row: ≤ 640 · 255, no overflow
  for (int x = a; x <= b; ++x) {
    s0 += px[3 * x];
    s1 += px[3 * x + 1];
    s2 += px[3 * x + 2];
  }
  sum[0] += s0;
  sum[1] += s1;
  sum[2] += s2;
}

}  // namespace

BlobColours blob_and_ring_colours(const cv::Mat& left_bgr, const ColourCandidate& candidate) {
  const cv::Rect& roi = candidate.region;
  const cv::Mat left_roi = left_bgr(roi);
  cv::Mat dilated;
  cv::dilate(candidate.blob_mask, dilated, cv::getStructuringElement(cv::MORPH_RECT, {9, 9}));
  // Integer sums over the blob's runs and over the runs of the dilated mask, the ring's as their
  // difference (the same sums as a pixel-by-pixel pass, without its per-pixel tests).
  std::array<long, 3> s_in{}, s_dil{};
  long n_in = 0, n_dil = 0;
  const cv::Point off = candidate.search.tl() - roi.tl();
  for (const PixelRun& run : candidate.blob.runs) {
    const int a = run.x0 + off.x, b = run.x1 + off.x;
    add_range(left_roi.ptr<unsigned char>(run.y + off.y), a, b, s_in);
    n_in += b - a + 1;
  }
  for (int y = 0; y < roi.height; ++y) {
    const unsigned char* d = dilated.ptr<unsigned char>(y);
    const unsigned char* px = left_roi.ptr<unsigned char>(y);
    for (int x = 0; x < roi.width;) {
      while (x < roi.width && !d[x]) ++x;
      if (x == roi.width) break;
      const int a = x;
      while (x < roi.width && d[x]) ++x;
      add_range(px, a, x - 1, s_dil);
      n_dil += x - a;
    }
  }
  const long n_out = n_dil - n_in;
  BlobColours c;
  for (int ch = 0; ch < 3; ++ch) {
    c.inside[ch] = n_in ? static_cast<double>(s_in[ch]) / static_cast<double>(n_in) : 0.0;
    c.ring[ch] =
        n_out ? static_cast<double>(s_dil[ch] - s_in[ch]) / static_cast<double>(n_out) : 0.0;
  }
  return c;
}

Result<cv::Mat> colour_contrast_image(const cv::Mat& left_bgr, const ColourCandidate& candidate) {
  const BlobColours c = blob_and_ring_colours(left_bgr, candidate);
  const Eigen::Vector3d &cin = c.inside, &cout = c.ring;
  Eigen::Vector3d w = cin - cout;
  // Remove the grey component: brightness texture of a grey floor → 0.
  w -= Eigen::Vector3d::Constant(w.mean());
  if (w.norm() < 1e-6)
    return Failure{FailureKind::degenerate, "the colour region has no chroma contrast"};
  const double contrast = std::abs(w.normalized().dot(cin - cout));
  const double scale = 150.0 / std::max(contrast, 1.0);  // stair ↔ surroundings ≈ 150 grey levels
  const Eigen::Vector3d ws = w.normalized() * scale;
  const double offset = 128.0 - ws.dot(0.5 * (cin + cout));
  cv::Mat proj;
  cv::transform(left_bgr(candidate.region), proj,
                cv::Matx14f(static_cast<float>(ws[0]), static_cast<float>(ws[1]),
                            static_cast<float>(ws[2]), static_cast<float>(offset)));
  proj.convertTo(proj, CV_8U);
  return proj;
}

EdgeSet region_edge_points(const BrownCamera& cam, const cv::Mat& region_image,
                           const cv::Rect& region, const features::EdgeOptions& options) {
  const cv::Rect crop(0, 0, region.width, region.height);
  const auto edge_pts = features::canny_subpixel_edge_points(region_image, crop, options);
  EdgeSet out;
  out.points_ideal_px.reserve(edge_pts.size());
  out.gradients.reserve(edge_pts.size());
  const Eigen::Vector2d origin(region.x, region.y);
  const RegionUndistorter undistorter(cam, region);
  for (const auto& e : edge_pts) {
    const auto qi = undistorter.ideal_px(e.q_px + origin);
    if (!qi) continue;
    out.points_ideal_px.push_back(*qi);
    out.gradients.push_back(e.gradient_dir);
  }
  return out;
}

}  // namespace stereoguide::stairs
