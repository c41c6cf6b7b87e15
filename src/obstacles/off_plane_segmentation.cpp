#include "stereoguide/obstacles/off_plane_segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/plane_homography.hpp"
#include "stereoguide/obstacles/floor_warp.hpp"

namespace stereoguide::obstacles {

namespace {

// Median of the valid pixels of a CV_32F image (nth_element on a copy).
double median_of(const cv::Mat& img, const cv::Mat& valid) {
  std::vector<float> v;
  v.reserve(static_cast<std::size_t>(img.total()));
  for (int r = 0; r < img.rows; ++r) {
    const float* p = img.ptr<float>(r);
    const unsigned char* m = valid.ptr<unsigned char>(r);
    for (int c = 0; c < img.cols; ++c)
      if (m[c]) v.push_back(p[c]);
  }
  if (v.empty()) return 0;
  auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

OffPlaneResult segment_off_plane(const StereoRig& rig, const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                 const OffPlaneOptions& options) {
  SG_EXPECTS(rig.ground.has_value());
  SG_EXPECTS(left_bgr.type() == CV_8UC3 && right_bgr.type() == CV_8UC3);
  SG_EXPECTS(left_bgr.size() == rig.image_size() && right_bgr.size() == rig.image_size());
  OffPlaneResult res;
  const cv::Rect full(0, 0, left_bgr.cols, left_bgr.rows);
  const cv::Rect r = options.region.empty() ? full : (options.region & full);
  res.right_to_left = cv::Mat::zeros(left_bgr.size(), CV_8UC3);
  res.valid = cv::Mat::zeros(left_bgr.size(), CV_8U);
  res.difference = cv::Mat::zeros(left_bgr.size(), CV_32F);
  res.mask = cv::Mat::zeros(left_bgr.size(), CV_8U);
  if (r.empty()) return res;
  // Everything below works on the region's crop only.
  const FloorWarpMaps maps = floor_warp_maps(rig, r);
  cv::Mat warped, valid;
  cv::remap(right_bgr, warped, maps.map_u(r), maps.map_v(r), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  valid = (maps.map_u(r) >= 0) & (maps.map_u(r) <= right_bgr.cols - 1) & (maps.map_v(r) >= 0) &
          (maps.map_v(r) <= right_bgr.rows - 1);
  cv::erode(valid, valid, cv::Mat(), cv::Point(-1, -1), 2);
  warped.copyTo(res.right_to_left(r));
  valid.copyTo(res.valid(r));

  // Photometric normalisation: right' = a·right + b per channel, (a, b) from the medians and
  // MADs of the two images over the valid area (robust to the off-plane part).
  cv::Mat lf, rf;
  left_bgr(r).convertTo(lf, CV_32F);
  warped.convertTo(rf, CV_32F);
  std::vector<cv::Mat> lc, rc;
  cv::split(lf, lc);
  cv::split(rf, rc);
  cv::Mat diff = cv::Mat::zeros(r.size(), CV_32F);
  for (int ch = 0; ch < 3; ++ch) {
    const double ml = median_of(lc[ch], valid), mr = median_of(rc[ch], valid);
    cv::Mat dl, dr;
    cv::absdiff(lc[ch], cv::Scalar(ml), dl);
    cv::absdiff(rc[ch], cv::Scalar(mr), dr);
    const double sl = median_of(dl, valid), sr = median_of(dr, valid);
    const double a = sr > 1e-6 ? sl / sr : 1.0;
    cv::Mat rn = rc[ch] * a + (ml - a * mr), d;
    cv::absdiff(lc[ch], rn, d);
    diff += d / 3.0;
  }
  diff.setTo(0, valid == 0);
  if (options.smoothing_px > 0) cv::GaussianBlur(diff, diff, cv::Size(0, 0), options.smoothing_px);
  diff.copyTo(res.difference(r));
  // Most pixels of a region agree with the floor warp (on the floor, or inside uniform paint whose
  // displaced copy has the same colour), so the median difference is the noise level.
  const double med = median_of(diff, valid);
  res.threshold = std::max(options.min_threshold, options.threshold_factor * med);
  cv::Mat mask = (diff > res.threshold) & valid;
  if (options.close_px > 1) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(options.close_px, options.close_px));
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, k);
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)));
  }
  mask.copyTo(res.mask(r));

  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  const Eigen::Vector3d foot = -rig.ground->d_m * rig.ground->normal_left;
  for (int l = 1; l < n; ++l) {
    const int area = stats.at<int>(l, cv::CC_STAT_AREA);
    if (area < options.min_area_px) continue;
    OffPlaneRegion reg;
    const cv::Rect box(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                       stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
    reg.bbox_px = box + r.tl();
    reg.area_px = area;
    double best = 1e300;
    for (int u = box.x; u < box.x + box.width; ++u) {
      for (int v = box.y + box.height - 1; v >= box.y; --v) {
        if (labels.at<int>(v, u) != l) continue;
        if (const auto p = floor_point_from_left_pixel(rig, Eigen::Vector2d(u + r.x, v + r.y))) {
          reg.footprint_left_m.push_back(*p);
          const double dist = (*p - foot).norm();
          if (dist < best) {
            best = dist;
            reg.nearest_left_m = *p;
          }
        }
        break;
      }
    }
    if (reg.footprint_left_m.empty()) continue;
    reg.nearest_distance_m = best;
    res.regions.push_back(std::move(reg));
  }
  std::sort(res.regions.begin(), res.regions.end(), [](const auto& a, const auto& b) { return a.area_px > b.area_px; });
  return res;
}

cv::Mat draw_off_plane_overlay(const cv::Mat& left_bgr, const OffPlaneResult& result) {
  cv::Mat out = left_bgr.clone();
  cv::Mat tint(out.size(), CV_8UC3, cv::Scalar(0, 0, 255));
  cv::Mat blended;
  cv::addWeighted(out, 0.6, tint, 0.4, 0, blended);
  blended.copyTo(out, result.mask);
  for (const auto& r : result.regions) {
    cv::rectangle(out, r.bbox_px, cv::Scalar(0, 255, 255), 2);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f m", r.nearest_distance_m);
    cv::putText(out, buf, {r.bbox_px.x, std::max(12, r.bbox_px.y - 4)}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace stereoguide::obstacles
