#include "stereoguide/obstacles/off_plane_segmentation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>

#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/plane_homography.hpp"
#include "stereoguide/obstacles/floor_warp.hpp"

namespace stereoguide::obstacles {

namespace {

// Median (the element at index ⌊N/2⌋ of the sorted values, as nth_element gives) of integer
// values 0..bins−1 from their histogram; 0 if empty.
int histogram_median(const std::vector<int>& hist, long total) {
  long cum = 0;
  for (int k = 0; k < static_cast<int>(hist.size()); ++k) {
    cum += hist[k];
    if (cum > total / 2) return k;
  }
  return 0;
}

}  // namespace

void check_off_plane_input(const StereoRig& rig, const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                           const OffPlaneOptions& options, const std::string& where) {
  if (!rig.ground)
    throw Error("the rig has no ground_plane (stereoguide ground adds one)", where + ":rig");
  for (const auto& [image, side] :
       {std::pair{&left_bgr, ":left"}, std::pair{&right_bgr, ":right"}}) {
    if (image->type() != CV_8UC3)
      throw Error("expected an 8-bit 3-channel BGR image", where + side);
    if (image->size() != rig.image_size())
      throw Error("image is " + std::to_string(image->cols) + "x" + std::to_string(image->rows) +
                      ", the rig's size is " + std::to_string(rig.image_size().width) + "x" +
                      std::to_string(rig.image_size().height),
                  where + side);
  }
  if (options.min_area_px < 1) throw Error("must be at least 1", where + ":min_area_px");
  if (!(options.threshold_factor >= 0))
    throw Error("must be at least 0", where + ":threshold_factor");
  if (!(options.min_threshold >= 0)) throw Error("must be at least 0", where + ":min_threshold");
}

OffPlaneResult segment_off_plane(const StereoRig& rig, const cv::Mat& left_bgr,
                                 const cv::Mat& right_bgr, const OffPlaneOptions& options) {
  SG_EXPECTS(rig.ground.has_value());
  SG_EXPECTS(left_bgr.type() == CV_8UC3 && right_bgr.type() == CV_8UC3);
  SG_EXPECTS(left_bgr.size() == rig.image_size() && right_bgr.size() == rig.image_size());
  OffPlaneResult res;
  const cv::Rect full(0, 0, left_bgr.cols, left_bgr.rows);
  const cv::Rect rf = options.region.empty() ? full : (options.region & full);
  res.region = rf;
  const int t = options.subsample;
  SG_EXPECTS(t >= 1 && (t == 1 || (!options.full_size_outputs && !options.find_regions)));
  // r: the processed grid (the region itself, or its every t-th pixel), with the region's origin.
  const cv::Rect r(rf.x, rf.y, (rf.width + t - 1) / t, (rf.height + t - 1) / t);
  const cv::Size out_size = options.full_size_outputs ? left_bgr.size() : r.size();
  const cv::Rect out_r = options.full_size_outputs ? r : cv::Rect(0, 0, r.width, r.height);
  res.right_to_left = cv::Mat::zeros(out_size, CV_8UC3);
  res.valid = cv::Mat::zeros(out_size, CV_8U);
  res.difference = cv::Mat::zeros(out_size, CV_32F);
  res.mask = cv::Mat::zeros(out_size, CV_8U);
  if (r.empty()) return res;
  // Everything below works on the region's crop only.
  const FloorWarpMaps maps = floor_warp_maps_cropped(rig, rf, options.warp_grid_px, t);
  cv::Mat warped, valid;
  cv::remap(right_bgr, warped, maps.map_u, maps.map_v, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar::all(0));
  valid.create(r.size(), CV_8U);
  {
    const float u_max = static_cast<float>(right_bgr.cols - 1),
                v_max = static_cast<float>(right_bgr.rows - 1);
    for (int y = 0; y < r.height; ++y) {
      const float* mu = maps.map_u.ptr<float>(y);
      const float* mv = maps.map_v.ptr<float>(y);
      unsigned char* m = valid.ptr<unsigned char>(y);
      for (int x = 0; x < r.width; ++x)
        m[x] = ((mu[x] >= 0) & (mu[x] <= u_max) & (mv[x] >= 0) & (mv[x] <= v_max))
                   ? 255
                   : 0;  // branch-free
    }
  }
  cv::erode(valid, valid, cv::Mat(), cv::Point(-1, -1), 2);
  warped.copyTo(res.right_to_left(out_r));
  valid.copyTo(res.valid(out_r));

  // Photometric normalisation: right' = a·right + b per channel. b from the medians; a, the
  // gain, as the median of (left − median_l) / (right − median_r) over the pixels whose left and
  // right values both differ from their medians by at least kMinSpread levels, on the same side
  // (symmetric in the two images, so noise pushing one value over the cut biases neither way). A
  // ratio of spreads (MADs) would be robust to the off-plane part too, but not to a region mostly
  // of uniform paint, whose MAD is the noise: a solid mat filling the region then gave the floor
  // texture around it a gain off by ±20 %, and the texture looked off the plane. All from 256-bin
  // histograms and one ratio histogram (O(N)).
  cv::Mat left_r = left_bgr(rf);
  if (t > 1) {
    cv::Mat sub(r.size(), CV_8UC3);
    for (int y = 0; y < r.height; ++y) {
      const cv::Vec3b* src = left_r.ptr<cv::Vec3b>(t * y);
      cv::Vec3b* dst = sub.ptr<cv::Vec3b>(y);
      for (int x = 0; x < r.width; ++x) dst[x] = src[t * x];
    }
    left_r = sub;
  }
  std::array<std::vector<int>, 3> hl, hr;
  for (int ch = 0; ch < 3; ++ch) {
    hl[ch].assign(256, 0);
    hr[ch].assign(256, 0);
  }
  long n_valid = 0;
  for (int y = 0; y < r.height; ++y) {
    const unsigned char* pl = left_r.ptr<unsigned char>(y);
    const unsigned char* pr = warped.ptr<unsigned char>(y);
    const unsigned char* m = valid.ptr<unsigned char>(y);
    for (int x = 0; x < r.width; ++x) {
      if (!m[x]) continue;
      ++n_valid;
      for (int ch = 0; ch < 3; ++ch) {
        ++hl[ch][pl[3 * x + ch]];
        ++hr[ch][pr[3 * x + ch]];
      }
    }
  }
  std::array<int, 3> med_l{}, med_r{};
  for (int ch = 0; ch < 3; ++ch) {
    med_l[ch] = histogram_median(hl[ch], n_valid);
    med_r[ch] = histogram_median(hr[ch], n_valid);
  }
  // Gain ratios in log₂, bins of 1/128 over [−1, 1] (gains 0.5–2); outside: clamped to the ends.
  constexpr int kMinSpread = 8, kRatioBins = 256;
  std::array<std::vector<int>, 3> h_ratio;
  std::array<long, 3> n_ratio{};
  for (auto& h : h_ratio) h.assign(kRatioBins, 0);
  static const std::array<float, 256> log2_of = [] {  // log₂ k for the 8-bit differences
    std::array<float, 256> t{};
    for (int k = 1; k < 256; ++k) t[static_cast<std::size_t>(k)] = static_cast<float>(std::log2(k));
    return t;
  }();
  for (int y = 0; y < r.height; ++y) {
    const unsigned char* pl = left_r.ptr<unsigned char>(y);
    const unsigned char* pr = warped.ptr<unsigned char>(y);
    const unsigned char* m = valid.ptr<unsigned char>(y);
    for (int x = 0; x < r.width; ++x) {
      if (!m[x]) continue;
      for (int ch = 0; ch < 3; ++ch) {
        const int dr = pr[3 * x + ch] - med_r[ch], dl = pl[3 * x + ch] - med_l[ch];
        if (std::min(std::abs(dl), std::abs(dr)) < kMinSpread || (dl > 0) != (dr > 0)) continue;
        const float lg = log2_of[static_cast<std::size_t>(std::abs(dl))] -
                         log2_of[static_cast<std::size_t>(std::abs(dr))];
        ++h_ratio[ch]
                 [std::clamp(static_cast<int>((lg + 1.0f) * (kRatioBins / 2)), 0, kRatioBins - 1)];
        ++n_ratio[ch];
      }
    }
  }
  std::array<float, 3> gain{1, 1, 1}, bias{0, 0, 0};
  for (int ch = 0; ch < 3; ++ch) {
    // Too few spread pixels (a region of one flat colour): equal gains, the medians' offset only.
    const double a =
        n_ratio[ch] >= std::max(50L, n_valid / 50)
            ? std::exp2((histogram_median(h_ratio[ch], n_ratio[ch]) + 0.5) / (kRatioBins / 2) - 1.0)
            : 1.0;
    gain[ch] = static_cast<float>(a);
    bias[ch] = static_cast<float>(med_l[ch] - a * med_r[ch]);
  }
  cv::Mat diff(r.size(), CV_32F);
  for (int y = 0; y < r.height; ++y) {
    const unsigned char* pl = left_r.ptr<unsigned char>(y);
    const unsigned char* pr = warped.ptr<unsigned char>(y);
    const unsigned char* m = valid.ptr<unsigned char>(y);
    float* d = diff.ptr<float>(y);
    for (int x = 0; x < r.width; ++x) {  // branch-free (vectorisable); invalid pixels → 0
      const float s = std::abs(pl[3 * x] - (gain[0] * pr[3 * x] + bias[0])) +
                      std::abs(pl[3 * x + 1] - (gain[1] * pr[3 * x + 1] + bias[1])) +
                      std::abs(pl[3 * x + 2] - (gain[2] * pr[3 * x + 2] + bias[2]));
      d[x] = m[x] ? s * (1.0f / 3.0f) : 0.0f;
    }
  }
  if (options.smoothing_px > 0)
    cv::GaussianBlur(diff, diff, cv::Size(0, 0), options.smoothing_px / t);
  diff.copyTo(res.difference(out_r));
  // Most pixels of a region agree with the floor warp (on the floor, or inside uniform paint whose
  // displaced copy has the same colour), so the median difference is the noise level. Median
  // from a histogram of 1/64 grey-level bins (the threshold needs nothing finer).
  constexpr int kBinsPerLevel = 64;
  std::vector<int> hd(256 * kBinsPerLevel + 1, 0);
  for (int y = 0; y < r.height; ++y) {
    const float* d = diff.ptr<float>(y);
    const unsigned char* m = valid.ptr<unsigned char>(y);
    for (int x = 0; x < r.width; ++x)
      if (m[x])
        ++hd[static_cast<std::size_t>(
            std::clamp(static_cast<int>(d[x] * kBinsPerLevel), 0, 256 * kBinsPerLevel))];
  }
  const double med = (histogram_median(hd, n_valid) + 0.5) / kBinsPerLevel;
  res.threshold = std::max(options.min_threshold, options.threshold_factor * med);
  cv::Mat mask = (diff > res.threshold) & valid;
  const int close_px = t == 1 ? options.close_px : std::max(3, (options.close_px / t) | 1);
  if (options.close_px > 1) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(close_px, close_px));
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, k);
    if (t == 1)
      cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                       cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)));
  }
  mask.copyTo(res.mask(out_r));
  if (!options.find_regions) return res;

  cv::Mat labels, stats, centroids;
  const int n =
      cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S, cv::CCL_GRANA);
  const Eigen::Vector3d foot = -rig.ground->d_m * rig.ground->normal_left;
  // Where the measurement stops short of the image border: the band the right camera does not
  // see, the horizon, the crop. The valid mask is eroded twice by 3×3 and then closed, so a region
  // cut there stops a few pixels before it.
  constexpr int kBorder = 4;
  cv::Mat near_invalid;
  cv::dilate(valid == 0, near_invalid,
             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * kBorder + 1, 2 * kBorder + 1)));
  for (int l = 1; l < n; ++l) {
    const int area = stats.at<int>(l, cv::CC_STAT_AREA);
    if (area < options.min_area_px) continue;
    OffPlaneRegion reg;
    const cv::Rect box(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                       stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
    reg.bbox_px = box + r.tl();
    reg.area_px = area;
    {
      const cv::Rect& b = reg.bbox_px;
      bool cut = b.x <= r.x + kBorder || b.y <= r.y + kBorder ||
                 b.x + b.width >= r.x + r.width - kBorder ||
                 b.y + b.height >= r.y + r.height - kBorder;  // the region (crop) or image border
      for (int v = box.y; v < box.y + box.height && !cut; ++v) {
        const int* lab = labels.ptr<int>(v);
        const unsigned char* z = near_invalid.ptr<unsigned char>(v);
        for (int u = box.x; u < box.x + box.width && !cut; ++u) cut = lab[u] == l && z[u];
      }
      reg.cut_by_image_border = cut;
    }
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
  std::sort(res.regions.begin(), res.regions.end(),
            [](const auto& a, const auto& b) { return a.area_px > b.area_px; });
  return res;
}

cv::Mat draw_off_plane_overlay(const cv::Mat& left_bgr, const OffPlaneResult& result) {
  cv::Mat out = left_bgr.clone();
  cv::Mat tint(out.size(), CV_8UC3, cv::Scalar(0, 0, 255));
  cv::Mat blended;
  cv::addWeighted(out, 0.6, tint, 0.4, 0, blended);
  if (result.mask.size() == out.size())
    blended.copyTo(out, result.mask);
  else if (result.mask.size() ==
           result.region.size())  // region-sized result (full_size_outputs = false)
    blended(result.region).copyTo(out(result.region), result.mask);
  for (const auto& r : result.regions) {
    cv::rectangle(out, r.bbox_px, cv::Scalar(0, 255, 255), 2);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f m", r.nearest_distance_m);
    cv::putText(out, buf, {r.bbox_px.x, std::max(12, r.bbox_px.y - 4)}, cv::FONT_HERSHEY_SIMPLEX,
                0.5, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace stereoguide::obstacles
