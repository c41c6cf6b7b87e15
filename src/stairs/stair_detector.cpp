#include "stereoguide/stairs/stair_detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/plane_homography.hpp"
#include "stereoguide/geometry/triangulation.hpp"
#include "stereoguide/obstacles/off_plane_segmentation.hpp"
#include "stereoguide/stairs/colour_blob.hpp"

namespace stereoguide::stairs {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Ideal (undistorted) pixel ↔ distorted pixel of a camera.
std::optional<Eigen::Vector2d> to_ideal(const BrownCamera& cam, const Eigen::Vector2d& q_px) {
  const auto xy = cam.undistort(cam.pixel_to_normalized(q_px));
  if (!xy) return std::nullopt;
  return cam.normalized_to_pixel(*xy);
}
Eigen::Vector2d to_distorted(const BrownCamera& cam, const Eigen::Vector2d& q_ideal) {
  return cam.normalized_to_pixel(cam.distort(cam.pixel_to_normalized(q_ideal)));
}
Eigen::Vector3d ray_of_ideal(const BrownCamera& cam, const Eigen::Vector2d& q_ideal) {
  return cam.pixel_to_normalized(q_ideal).homogeneous();
}

std::optional<Eigen::Vector3d> floor_point_ideal(const StereoRig& rig,
                                                 const Eigen::Vector2d& q_ideal) {
  return intersect_ray_plane(Eigen::Vector3d::Zero(), ray_of_ideal(rig.left, q_ideal),
                             rig.ground->normal_left, rig.ground->d_m);
}

// Mean height above the floor of the points of an (ideal-pixel) image line where their rays meet
// the vertical riser plane through floor points a, b.
std::optional<double> height_on_riser(const StereoRig& rig, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const features::RefinedLine& line) {
  const Eigen::Vector3d n_floor = rig.ground->normal_left;
  Eigen::Vector3d m = n_floor.cross(b - a);
  if (m.norm() < 1e-9) return std::nullopt;
  m.normalize();
  const double dm = -m.dot(a);
  double sum = 0;
  int k = 0;
  for (int s = 0; s <= 8; ++s) {
    const double t = line.t_min + (line.t_max - line.t_min) * s / 8.0;
    const auto p = intersect_ray_plane(Eigen::Vector3d::Zero(),
                                       ray_of_ideal(rig.left, line.point_at(t)), m, dm);
    if (!p) continue;
    sum += rig.ground->signed_distance_m(*p);
    ++k;
  }
  if (k == 0) return std::nullopt;
  return sum / k;
}

// The fraction of a baseline's extent (ideal pixels; its ends' floor points a, b) that a line
// above it covers, both measured along the stair's width: the line's ends cut the vertical riser
// plane through a, b and are projected on a → b. nullopt if a ray misses the floor or the plane.
std::optional<double> riser_top_coverage(const StereoRig& rig, const features::RefinedLine& base,
                                         const features::RefinedLine& top) {
  const auto a = floor_point_ideal(rig, base.start()), b = floor_point_ideal(rig, base.end());
  if (!a || !b) return std::nullopt;
  const Eigen::Vector3d ab = *b - *a;
  const double len = ab.norm();
  Eigen::Vector3d m = rig.ground->normal_left.cross(ab);
  if (len < 1e-9 || m.norm() < 1e-9) return std::nullopt;
  m.normalize();
  const Eigen::Vector3d dir = ab / len;
  double t[2];
  for (int e = 0; e < 2; ++e) {
    const auto p =
        intersect_ray_plane(Eigen::Vector3d::Zero(),
                            ray_of_ideal(rig.left, e ? top.end() : top.start()), m, -m.dot(*a));
    if (!p) return std::nullopt;
    t[e] = dir.dot(*p - *a);
  }
  const double overlap = std::min(std::max(t[0], t[1]), len) - std::max(std::min(t[0], t[1]), 0.0);
  return std::max(0.0, overlap) / len;
}

// Fraction of samples along a line (ideal pixels), offset along its normal, that fall on the mask.
// `mask` covers the image rectangle `mask_rect` (a region-sized mask); samples outside it count
// as off the mask when inside the image, and are skipped outside the image.
double mask_fraction_along(const cv::Mat& mask, const cv::Rect& mask_rect, const BrownCamera& cam,
                           const features::RefinedLine& line, double offset_px) {
  int hit = 0, n = 0;
  const int samples = 24;
  for (int s = 1; s < samples; ++s) {
    const double t = line.t_min + (line.t_max - line.t_min) * s / samples;
    const Eigen::Vector2d q = to_distorted(cam, line.point_at(t) + offset_px * line.normal);
    const int u = static_cast<int>(std::lround(q.x())), v = static_cast<int>(std::lround(q.y()));
    if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
    ++n;
    const int x = u - mask_rect.x, y = v - mask_rect.y;
    hit += x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<unsigned char>(y, x) != 0;
  }
  return n ? static_cast<double>(hit) / n : 0.0;
}

// Ideal pixels of distorted left-image pixels inside a region, fast: exact undistortion at grid
// nodes `step` px apart, bilinear interpolation between them (error ≈ step²/8 · |∂²q_ideal/∂q²|,
// ~0.1–0.2 px at 32 px on the humanoid lenses), then one Newton step on distort(x) = x_d, which
// squares the (normalised) error: below 1e-4 px. Points whose cell has an undefined node, or whose
// interpolated start is far off, fall back to the exact iterative undistortion.
class RegionUndistorter {
 public:
  RegionUndistorter(const BrownCamera& cam, const cv::Rect& region, int step = 32)
      : cam_(cam), region_(region), step_(step) {
    nx_ = region.width / step + 2;
    ny_ = region.height / step + 2;
    nodes_.resize(static_cast<std::size_t>(nx_ * ny_));
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i)
        nodes_[static_cast<std::size_t>(j * nx_ + i)] =
            cam.undistort(cam.pixel_to_normalized({region.x + i * step, region.y + j * step}));
  }

  std::optional<Eigen::Vector2d> ideal_px(const Eigen::Vector2d& q_px) const {
    const Eigen::Vector2d xd = cam_.pixel_to_normalized(q_px);
    const double gx = (q_px.x() - region_.x) / step_, gy = (q_px.y() - region_.y) / step_;
    const int i = static_cast<int>(std::floor(gx)), j = static_cast<int>(std::floor(gy));
    if (i >= 0 && j >= 0 && i + 1 < nx_ && j + 1 < ny_) {
      const auto& n00 = nodes_[static_cast<std::size_t>(j * nx_ + i)];
      const auto& n10 = nodes_[static_cast<std::size_t>(j * nx_ + i + 1)];
      const auto& n01 = nodes_[static_cast<std::size_t>((j + 1) * nx_ + i)];
      const auto& n11 = nodes_[static_cast<std::size_t>((j + 1) * nx_ + i + 1)];
      if (n00 && n10 && n01 && n11) {
        const double a = gx - i, b = gy - j;
        Eigen::Vector2d x = (1 - b) * ((1 - a) * *n00 + a * *n10) + b * ((1 - a) * *n01 + a * *n11);
        Eigen::Matrix2d J;
        const Eigen::Vector2d f = cam_.distort(x, &J) - xd;
        if (f.norm() < 1e-3 && std::abs(J.determinant()) > 1e-12) {
          x -= J.inverse() * f;
          return cam_.normalized_to_pixel(x);
        }
      }
    }
    return to_ideal(cam_, q_px);
  }

 private:
  const BrownCamera& cam_;
  cv::Rect region_;
  int step_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::optional<Eigen::Vector2d>> nodes_;
};

// Full-size grey images for the SAD matching, all zero between uses (see detect_stairs, 6).
struct GreyBands {
  struct Band {
    cv::Mat* image;
    cv::Rect rect;
  };
  cv::Mat left, right;
  std::vector<Band> used;
  void clear_used() {
    for (const Band& b : used) (*b.image)(b.rect).setTo(0);
    used.clear();
  }
};
GreyBands& grey_bands(const cv::Size& size) {
  thread_local GreyBands g;
  g.clear_used();  // after an exception between conversion and clearing
  if (g.left.size() != size) g.left = cv::Mat::zeros(size, CV_8U);
  if (g.right.size() != size) g.right = cv::Mat::zeros(size, CV_8U);
  return g;
}

LineSegmentPx segment_px(const BrownCamera& cam, const features::RefinedLine& l) {
  return {to_distorted(cam, l.start()), to_distorted(cam, l.end())};
}

// The same line with its normal, direction and extent turned around.
features::RefinedLine reversed(features::RefinedLine L) {
  L.normal = -L.normal;
  L.offset_px = -L.offset_px;
  L.direction = -L.direction;
  std::swap(L.t_min, L.t_max);
  L.t_min = -L.t_min;
  L.t_max = -L.t_max;
  return L;
}

}  // namespace

FloorLineMeasure measure_floor_line(const GroundPlane& ground, const Eigen::Vector3d& a_left,
                                    const Eigen::Vector3d& b_left) {
  // Floor frame (geometry/plane_homography.hpp): origin under the camera, x forward, y left, z up.
  const Eigen::Isometry3d T_lf = T_left_floor(ground);
  const Eigen::Isometry3d T_fl = T_lf.inverse();
  const Eigen::Vector2d a = (T_fl * a_left).head<2>(), b = (T_fl * b_left).head<2>();
  const Eigen::Vector2d dir = (b - a).normalized();
  Eigen::Vector2d nrm(-dir.y(), dir.x());
  // Normal pointing away from the robot: the origin lies behind the line.
  if (nrm.dot(a) < 0) nrm = -nrm;
  FloorLineMeasure m;
  m.distance_m = nrm.dot(a);
  m.yaw_deg = std::atan2(nrm.y(), nrm.x()) * kRadToDeg;
  m.normal_away_left = T_lf.linear() * Eigen::Vector3d(nrm.x(), nrm.y(), 0);
  return m;
}

StairObservation detect_stairs(const StereoRig& rig, const cv::Mat& left_bgr,
                               const cv::Mat& right_bgr, const StairOptions& options) {
  if (!rig.ground)
    throw Error(
        "the rig has no ground_plane; measure one with `stereoguide ground --rig RIG --left L "
        "--right R "
        "(--board 9x6 --square S | --height H --pitch-deg P) -o RIG`",
        "rig:ground_plane");
  if (left_bgr.size() != rig.image_size() || right_bgr.size() != rig.image_size())
    throw Error("image size " + std::to_string(left_bgr.cols) + "x" +
                    std::to_string(left_bgr.rows) + " / " + std::to_string(right_bgr.cols) + "x" +
                    std::to_string(right_bgr.rows) + " differs from the rig's " +
                    std::to_string(rig.left.width) + "x" + std::to_string(rig.left.height),
                "images");
  if (left_bgr.type() != CV_8UC3 || right_bgr.type() != CV_8UC3)
    throw Error("images must be 8-bit BGR", "images");
  // Yaw is measured from the camera's forward direction on the floor (DESIGN.md `stairs`), which
  // a camera looking straight down does not have (T_left_floor's precondition; it aborted).
  const Eigen::Vector3d& n_floor = rig.ground->normal_left;
  if ((Eigen::Vector3d::UnitZ() - n_floor * n_floor.z()).norm() <= 1e-9)
    throw Error(
        "the left camera looks straight down at the floor (optical axis along the ground plane's "
        "normal), so a "
        "stair's yaw from the camera's forward direction is undefined",
        "rig:ground_plane");
  const auto t_start = Clock::now();
  StairObservation obs;
  auto not_found = [&](const std::string& why) {
    obs.found = false;
    obs.reason = why;
    obs.timing.total_ms = ms_since(t_start);
    return obs;
  };

  // 1. Colour candidates. The largest blob is found on a 4× subsampled image (1/16 of the
  // colour conversions), then the mask is recomputed at full resolution only around it.
  auto t0 = Clock::now();
  constexpr int kCoarse = 4;
  const cv::Rect image_rect(0, 0, left_bgr.cols, left_bgr.rows);
  auto colour_mask = [&](const cv::Mat& bgr) {
    cv::Mat hsv, m;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    if (options.hsv_low[0] <= options.hsv_high[0]) {
      cv::inRange(hsv, options.hsv_low, options.hsv_high, m);
    } else {  // hue range through 0 (red): [low, 180) ∪ [0, high]
      cv::Mat m2;
      cv::inRange(hsv, options.hsv_low, cv::Scalar(180, options.hsv_high[1], options.hsv_high[2]),
                  m);
      cv::inRange(hsv, cv::Scalar(0, options.hsv_low[1], options.hsv_low[2]), options.hsv_high, m2);
      m |= m2;
    }
    return m;
  };
  // Blob choice: exactly the largest component of connectedComponentsWithStats, from row runs
  // (stairs/colour_blob.hpp).
  cv::Rect search;
  {
    // Every kCoarse-th pixel (what INTER_NEAREST resizing picks, without its set-up cost).
    cv::Mat small(left_bgr.rows / kCoarse, left_bgr.cols / kCoarse, CV_8UC3);
    for (int y = 0; y < small.rows; ++y) {
      const cv::Vec3b* src = left_bgr.ptr<cv::Vec3b>(kCoarse * y);
      cv::Vec3b* dst = small.ptr<cv::Vec3b>(y);
      for (int x = 0; x < small.cols; ++x) dst[x] = src[kCoarse * x];
    }
    const auto coarse = largest_blob(colour_mask(small));
    if (!coarse || kCoarse * kCoarse * coarse->area_px < options.min_blob_area_px) {
      obs.timing.colour_ms = ms_since(t0);
      return not_found("no region of the stair colour");
    }
    const int pad =
        2 * kCoarse;  // full-resolution pixels between the subsampled ones, and the opening
    search =
        cv::Rect(kCoarse * coarse->bbox.x - pad, kCoarse * coarse->bbox.y - pad,
                 kCoarse * coarse->bbox.width + 2 * pad, kCoarse * coarse->bbox.height + 2 * pad) &
        image_rect;
  }
  cv::Mat mask = colour_mask(left_bgr(search));
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  const auto fine = largest_blob(mask);
  obs.timing.colour_ms = ms_since(t0);
  if (!fine || fine->area_px < options.min_blob_area_px)
    return not_found("no region of the stair colour");
  const cv::Rect blob = fine->bbox + search.tl();
  const int margin = 8;
  const cv::Rect roi = cv::Rect(blob.x - margin, blob.y - margin, blob.width + 2 * margin,
                                blob.height + 2 * margin) &
                       image_rect;
  obs.candidate_px = roi;
  // The blob's mask over the candidate region (region-sized; the blob lies inside `search`).
  cv::Mat blob_mask = cv::Mat::zeros(roi.size(), CV_8U);
  paint_blob(*fine, blob_mask, search.tl() - roi.tl());

  // 2. Off the floor plane (METHODS A3): a flat patch of the colour painted on the floor is no
  // stair.
  if (options.require_off_plane) {
    t0 = Clock::now();
    obstacles::OffPlaneOptions oo;
    oo.region = roi;
    oo.min_area_px = 1;
    oo.full_size_outputs = false;
    oo.find_regions = false;
    // Half resolution: the question is only whether the blob's outline is displaced, which a
    // quarter of the pixels answers as well (stairs tests), at a quarter of the cost.
    constexpr int kSub = 2;
    oo.subsample = kSub;
    const auto off = obstacles::segment_off_plane(rig, left_bgr, right_bgr, oo);
    // Uniform paint shows parallax only where its outline is displaced, so count off-plane pixels
    // in the blob dilated by a few pixels, relative to the blob's area (both on the same grid).
    cv::Mat blob_sub(off.mask.size(), CV_8U);
    for (int y = 0; y < blob_sub.rows; ++y) {
      const unsigned char* src = blob_mask.ptr<unsigned char>(kSub * y);
      unsigned char* dst = blob_sub.ptr<unsigned char>(y);
      for (int x = 0; x < blob_sub.cols; ++x) dst[x] = src[kSub * x];
    }
    cv::Mat near_blob;
    const int m_sub = margin / kSub;
    cv::dilate(blob_sub, near_blob,
               cv::getStructuringElement(cv::MORPH_RECT, {2 * m_sub + 1, 2 * m_sub + 1}));
    const double frac = static_cast<double>(cv::countNonZero(off.mask & near_blob)) /
                        std::max(1, cv::countNonZero(blob_sub));
    obs.timing.off_plane_ms = ms_since(t0);
    if (frac < options.min_off_plane_fraction) {
      // A side-by-side rig's parallax runs along the image rows, so a band of uniform colour
      // across the whole image (a wide stair whose ends are out of view) shows none: a riser and
      // a stripe painted on the floor look alike there. Say so rather than call it flat.
      if (blob.x <= 1 && blob.br().x >= left_bgr.cols - 1)
        return not_found(
            "the colour region spans the image width, so its ends, where a stair stands out of the "
            "floor plane, are out of view (--no-off-plane-check measures it as a stair anyway)");
      // Most of it outside the right camera's view (a near stair seen with a wide baseline): its
      // outline there cannot show parallax either.
      if (2 * cv::countNonZero(off.valid & blob_sub) < cv::countNonZero(blob_sub))
        return not_found(
            "most of the colour region is out of the right camera's view, so the floor-plane check "
            "cannot see it stand off the floor (--no-off-plane-check measures it as a stair "
            "anyway)");
      return not_found("the colour region lies on the floor plane");
    }
  }

  // 3. Colour-contrast image: projection on the chroma of (stair colour − surroundings colour).
  t0 = Clock::now();
  const cv::Mat left_roi = left_bgr(roi);
  cv::Mat dilated;
  cv::dilate(blob_mask, dilated, cv::getStructuringElement(cv::MORPH_RECT, {9, 9}));
  // Mean colour of the blob and of the ring around it (dilated − blob, the dilation contains the
  // blob): integer sums over the blob's runs and over the runs of the dilated mask, the ring's
  // as their difference (the same sums as a pixel-by-pixel pass, without its per-pixel tests).
  cv::Scalar c_in, c_out;
  {
    std::array<long, 3> s_in{}, s_dil{};
    long n_in = 0, n_dil = 0;
    auto add_range = [](const unsigned char* px, int a, int b, std::array<long, 3>& sum) {
      int s0 = 0, s1 = 0, s2 = 0;  // one row: ≤ 640 · 255, no overflow
      for (int x = a; x <= b; ++x) {
        s0 += px[3 * x];
        s1 += px[3 * x + 1];
        s2 += px[3 * x + 2];
      }
      sum[0] += s0;
      sum[1] += s1;
      sum[2] += s2;
    };
    const cv::Point off = search.tl() - roi.tl();
    for (const PixelRun& run : fine->runs) {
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
    for (int ch = 0; ch < 3; ++ch) {
      c_in[ch] = n_in ? static_cast<double>(s_in[ch]) / static_cast<double>(n_in) : 0.0;
      c_out[ch] =
          n_out ? static_cast<double>(s_dil[ch] - s_in[ch]) / static_cast<double>(n_out) : 0.0;
    }
  }
  Eigen::Vector3d w(c_in[0] - c_out[0], c_in[1] - c_out[1], c_in[2] - c_out[2]);
  w -= Eigen::Vector3d::Constant(
      w.mean());  // remove the grey component: brightness texture of a grey floor → 0
  if (w.norm() < 1e-6) return not_found("the colour region has no chroma contrast");
  const Eigen::Vector3d cin(c_in[0], c_in[1], c_in[2]), cout(c_out[0], c_out[1], c_out[2]);
  const double contrast = std::abs(w.normalized().dot(cin - cout));
  const double scale = 150.0 / std::max(contrast, 1.0);  // stair ↔ surroundings ≈ 150 grey levels
  const Eigen::Vector3d ws = w.normalized() * scale;
  const double offset = 128.0 - ws.dot(0.5 * (cin + cout));
  cv::Mat proj_roi;
  cv::transform(left_roi, proj_roi,
                cv::Matx14f(static_cast<float>(ws[0]), static_cast<float>(ws[1]),
                            static_cast<float>(ws[2]), static_cast<float>(offset)));
  proj_roi.convertTo(proj_roi, CV_8U);
  // Edges of the region's crop only (smoothing and gradients replicate its border, so the crop's
  // outline makes no edge).
  const cv::Rect crop(0, 0, roi.width, roi.height);
  const auto edge_pts = features::canny_subpixel_edge_points(proj_roi, crop, options.edges);
  std::vector<Eigen::Vector2d> pts, grads;
  pts.reserve(edge_pts.size());
  grads.reserve(edge_pts.size());
  const Eigen::Vector2d roi_origin(roi.x, roi.y);
  const RegionUndistorter undistorter(rig.left, roi);
  for (const auto& e : edge_pts) {
    const auto qi = undistorter.ideal_px(e.q_px + roi_origin);
    if (!qi) continue;
    pts.push_back(*qi);
    grads.push_back(e.gradient_dir);
  }
  obs.timing.edges_ms = ms_since(t0);
  if (pts.size() < 20) return not_found("too few edges in the colour region");

  // 4. Hough + enhanced peaks; families.
  t0 = Clock::now();
  // Vote in coordinates centred on the points' bounding box, so the accumulator spans only the
  // region's half-diagonal in ρ (not the image's), then move the lines back: n·(q − c) = ρ ⇔
  // n·q = ρ + n·c.
  Eigen::Vector2d lo = pts[0], hi = pts[0];
  for (const auto& q : pts) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector2d centre = (0.5 * (lo + hi)).array().round();
  std::vector<Eigen::Vector2d> pts_c(pts.size());
  double rho_max = 1.0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    pts_c[k] = pts[k] - centre;
    rho_max = std::max(rho_max, pts_c[k].norm() + 2.0);
  }
  features::HoughAccumulator acc(rho_max, options.hough);
  acc.vote(pts_c, grads, options.hough_gradient_window_deg / kRadToDeg);
  auto lines =
      options.peak_detector == PeakDetector::enhanced ? acc.peaks_enhanced() : acc.peaks_nms();
  for (auto& l : lines) l.rho_px += l.normal().dot(centre);
  obs.hough_lines = static_cast<int>(lines.size());
  obs.timing.hough_ms = ms_since(t0);
  if (lines.size() < 2) return not_found("fewer than two lines in the colour region");

  // 5. Refine, classify against the colour mask, choose the baseline.
  t0 = Clock::now();
  // Lines are refined lazily, when a test below needs them (the steep outline sides never are).
  std::vector<std::optional<features::RefinedLine>> refined(lines.size());
  std::vector<char> refined_done(lines.size(), 0);
  auto refined_line = [&](int k) -> const std::optional<features::RefinedLine>& {
    if (!refined_done[k]) {
      refined[k] = features::refine_line(pts, lines[k], options.refine, &grads);
      refined_done[k] = 1;
    }
    return refined[k];
  };
  struct Candidate {
    int line = -1;
    double length = 0;
  };
  std::vector<Candidate> candidates;
  for (int k = 0; k < static_cast<int>(lines.size()); ++k) {
    // The refit moves a line by a fraction of a degree, so a Hough line steeper than ~66° cannot
    // pass the 60° test below: skip its refit.
    if (std::abs(std::sin(lines[k].theta_rad)) < 0.4) continue;
    if (!refined_line(k)) continue;
    const auto& L = *refined[k];
    // Orient the normal downward in the image (toward larger v: the floor side below the baseline).
    const features::RefinedLine Lo = L.normal.y() < 0 ? reversed(L) : L;
    if (std::abs(Lo.normal.y()) < 0.5)
      continue;  // the baseline is not steeper than 60° in the image
    const double above = mask_fraction_along(blob_mask, roi, rig.left, Lo, -options.side_probe_px);
    const double below = mask_fraction_along(blob_mask, roi, rig.left, Lo, options.side_probe_px);
    if (above < 0.7 || below > 0.3) continue;
    candidates.push_back(Candidate{k, Lo.length_px()});
  }
  if (candidates.empty())
    return not_found("no stair-coloured region with a straight lower edge on the floor");
  // Longest first; equal lengths keep the Hough order.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.length > b.length; });
  // The riser top of a candidate baseline: the nearest line above it, near-parallel to it, with
  // the colour on both sides. Candidates: every Hough line near-parallel to the baseline itself,
  // not the baseline's greedy family: families are seeded by their strongest line, so the edges of
  // a stair seen at 30° yaw, which converge by 4–5° in the image, can be split and leave the
  // baseline alone in its own.
  const double family_tol_rad = options.family_angle_tol_deg / kRadToDeg;
  struct Choice {
    int line = -1;
    features::RefinedLine B;
    std::optional<features::RefinedLine> top;
    double top_coverage = 0;
    std::vector<LineSegmentPx> family;
  };
  auto evaluate = [&](const Candidate& c) {
    Choice ch;
    ch.line = c.line;
    ch.B = *refined[c.line];
    if (ch.B.direction.x() < 0) ch.B = reversed(ch.B);  // direction toward increasing u
    const features::RefinedLine& B = ch.B;
    double top_gap_px = 1e300;
    const Eigen::Vector2d down = B.normal.y() > 0 ? B.normal : Eigen::Vector2d(-B.normal);
    const double base_theta_rad = lines[c.line].theta_rad;
    auto consider = [&](const features::RefinedLine& L) {
      const double gap = -down.dot(L.centroid - B.centroid);  // > 0: above the baseline
      if (gap < 2.0) return;
      const double a = mask_fraction_along(blob_mask, roi, rig.left, L, options.side_probe_px);
      const double b = mask_fraction_along(blob_mask, roi, rig.left, L, -options.side_probe_px);
      if (a < 0.7 || b < 0.7) return;
      // A riser top lies over its baseline; an edge of the colour beside it (another object's)
      // is none.
      const auto coverage = riser_top_coverage(rig, B, L);
      if (coverage && *coverage < options.min_riser_top_overlap) return;
      if (gap < top_gap_px) {
        top_gap_px = gap;
        ch.top = L;
        ch.top_coverage = coverage.value_or(0.0);  // unknown: not evidence of a riser top over it
      }
    };
    for (int k = 0; k < static_cast<int>(lines.size()); ++k) {
      if (k == c.line ||
          features::line_angle_difference_rad(lines[k].theta_rad, base_theta_rad) > family_tol_rad)
        continue;
      if (!refined_line(k)) continue;
      ch.family.push_back(segment_px(rig.left, *refined[k]));
      consider(*refined[k]);
    }
    // None within the angle tolerance: a near stair's edges converge faster than that toward the
    // vanishing point of the baseline's direction (1 m away, 15 cm up, 50° of yaw: ~5°). Lines
    // up to perspective_angle_tol_deg off the baseline's angle that pass through that point
    // (within vanishing_point_tol_deg, seen from their centroid) are parallel to it in 3D.
    const auto fa = floor_point_ideal(rig, B.start()), fb = floor_point_ideal(rig, B.end());
    if (!ch.top && fa && fb) {
      const Eigen::Vector3d D = *fb - *fa;
      const BrownCamera& cam = rig.left;
      const Eigen::Vector3d vp(cam.fx * D.x() + cam.cx * D.z(), cam.fy * D.y() + cam.cy * D.z(),
                               D.z());
      const double wide_tol_rad = options.perspective_angle_tol_deg / kRadToDeg;
      const double sin_vp_tol = std::sin(options.vanishing_point_tol_deg / kRadToDeg);
      for (int k = 0; k < static_cast<int>(lines.size()); ++k) {
        const double diff = features::line_angle_difference_rad(lines[k].theta_rad, base_theta_rad);
        if (k == c.line || diff <= family_tol_rad || diff > wide_tol_rad) continue;
        if (!refined_line(k)) continue;
        const auto& L = *refined[k];
        // sin of the angle between the line and the direction from its centroid to the
        // vanishing point v (homogeneous): |n·v_xy − c·v_z| / |v_xy − q·v_z|.
        const Eigen::Vector2d w = vp.head<2>() - L.centroid * vp.z();
        if (w.norm() < 1e-12) continue;
        if (std::abs(L.normal.dot(vp.head<2>()) - L.offset_px * vp.z()) / w.norm() > sin_vp_tol)
          continue;
        consider(L);
      }
    }
    return ch;
  };
  // A stair's first riser top runs along its whole baseline. The bottom edge of a stair's side
  // face (seen more squarely than its front beyond ~45° of yaw) also has the colour above and the
  // floor below, but the edge above it, the first tread's side, covers one tread of it only:
  // prefer the longest candidate whose riser top covers its baseline; if none does (a riser top
  // broken by an occluder), the longest.
  std::optional<Choice> chosen, longest;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    Choice ch = evaluate(candidates[i]);
    if (ch.top && ch.top_coverage >= options.min_riser_top_coverage) {
      chosen = std::move(ch);
      break;
    }
    if (i == 0) longest = std::move(ch);
  }
  if (!chosen) chosen = std::move(longest);
  obs.family_lines_px = std::move(chosen->family);
  const features::RefinedLine B = chosen->B;
  const std::optional<features::RefinedLine> top = chosen->top;
  obs.baseline_px = segment_px(rig.left, B);
  if (top) obs.riser_top_px = segment_px(rig.left, *top);
  obs.timing.lines_ms = ms_since(t0);

  // Partial: a baseline end at the image (or colour-region) border is not the stair's corner.
  const std::array<Eigen::Vector2d, 2> ends_ideal{B.start(), B.end()};
  std::array<Eigen::Vector2d, 2> ends_px{to_distorted(rig.left, ends_ideal[0]),
                                         to_distorted(rig.left, ends_ideal[1])};
  for (const auto& q : ends_px)
    if (!rig.left.contains(q, options.border_margin_px)) obs.partial = true;

  // 7a. Floor constraint.
  StairEstimate fc;
  for (int e = 0; e < 2; ++e) {
    const auto p = floor_point_ideal(rig, ends_ideal[e]);
    if (!p) return not_found("the baseline does not meet the floor in front of the camera");
    fc.endpoints_left_m[e] = *p;
  }
  const auto fm = measure_floor_line(*rig.ground, fc.endpoints_left_m[0], fc.endpoints_left_m[1]);
  fc.distance_m = fm.distance_m;
  fc.yaw_deg = fm.yaw_deg;
  if (top)
    fc.step_height_m = height_on_riser(rig, fc.endpoints_left_m[0], fc.endpoints_left_m[1], *top);
  // 1σ by first-order propagation of the line-fit uncertainty (offset, angle) — numerical. The
  // step height depends on both lines: the baseline places the riser plane, the top line cuts it.
  auto shifted = [](features::RefinedLine L, double d_offset, double d_angle) {
    L.centroid += d_offset * L.normal;
    const Eigen::Rotation2Dd rot(d_angle);
    L.normal = rot * L.normal;
    L.direction = rot * L.direction;
    L.offset_px = L.normal.dot(L.centroid);
    return L;
  };
  // The riser top moved by its 1σ in offset (fit plus systematic part) and in angle.
  std::vector<features::RefinedLine> top_perturbed;
  if (top)
    top_perturbed = {
        shifted(*top, std::hypot(top->sigma_offset_px, options.riser_top_systematic_px), 0),
        shifted(*top, 0, top->sigma_angle_rad)};
  {
    struct Shifted {
      FloorLineMeasure floor;
      std::optional<double> height_m;
    };
    std::vector<Shifted> perturbed;  // a perturbation whose rays miss the floor adds nothing
    auto measure = [&](const features::RefinedLine& base_line,
                       const std::optional<features::RefinedLine>& riser_top) {
      const auto pa = floor_point_ideal(rig, base_line.point_at(B.t_min));
      const auto pb = floor_point_ideal(rig, base_line.point_at(B.t_max));
      if (pa && pb)
        perturbed.push_back(
            {measure_floor_line(*rig.ground, *pa, *pb),
             riser_top ? height_on_riser(rig, *pa, *pb, *riser_top) : std::nullopt});
    };
    measure(shifted(B, B.sigma_offset_px, 0), top);
    measure(shifted(B, 0, B.sigma_angle_rad), top);
    for (const auto& T : top_perturbed) measure(B, T);
    double vd = 0, vy = 0, vh = 0;
    for (const auto& m : perturbed) {
      vd += std::pow(m.floor.distance_m - fm.distance_m, 2);
      vy += std::pow(m.floor.yaw_deg - fm.yaw_deg, 2);
      if (fc.step_height_m && m.height_m) vh += std::pow(*m.height_m - *fc.step_height_m, 2);
    }
    obs.floor_constraint_sigma.distance_m = std::sqrt(vd);
    obs.floor_constraint_sigma.yaw_deg = std::sqrt(vy);
    if (fc.step_height_m) obs.floor_constraint_sigma.step_height_m = std::sqrt(vh);
  }
  obs.floor_constraint = fc;
  // A stair has a riser: an edge of the colour above the baseline at a real height (a mat or a
  // painted patch on the floor has none).
  if (!fc.step_height_m) return not_found("no riser edge above the baseline");
  if (*fc.step_height_m < options.min_step_height_m ||
      *fc.step_height_m > options.max_step_height_m)
    return not_found("the edge above the baseline is not at a step height (" +
                     std::to_string(static_cast<int>(std::lround(*fc.step_height_m * 1000))) +
                     " mm)");

  // 6 + 7b. ROI SAD matching of the end points and triangulation.
  t0 = Clock::now();
  // Grey images only where the blocks are read: full-size zero images converted only in
  // rectangles around the left end points and around the right search curves (SAD ROIs), with a
  // 4 px margin beyond the blocks. The two images are kept from call to call (per thread) and
  // the rectangles zeroed again after use, so each call starts from all-zero images without
  // allocating and clearing 2 × w × h bytes.
  GreyBands& grey = grey_bands(left_bgr.size());
  cv::Mat& lg = grey.left;
  cv::Mat& rg = grey.right;
  auto grey_rect = [&grey](const cv::Mat& bgr, cv::Mat& g, double u_lo, double u_hi, double v_lo,
                           double v_hi) {
    // Clamped as doubles first: a projection far outside the image must not overflow the int.
    const double pad = 4;
    auto bound = [](double x, int n) {
      return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(n)));
    };
    const int a = bound(std::floor(v_lo) - pad, bgr.rows),
              b = bound(std::ceil(v_hi) + pad + 1, bgr.rows);
    const int c = bound(std::floor(u_lo) - pad, bgr.cols),
              d = bound(std::ceil(u_hi) + pad + 1, bgr.cols);
    if (b > a && d > c) {
      const cv::Rect r(c, a, d - c, b - a);
      cv::Mat dst = g(r);
      cv::cvtColor(bgr(r), dst, cv::COLOR_BGR2GRAY);
      grey.used.push_back({&g, r});
    }
  };
  // The ROI of a left point's search: depths bracketing its expected depth z_m (a small stretch of
  // the epipolar curve), with the grey pixels both blocks read converted.
  auto sad_roi = [&](const Eigen::Vector2d& q_px, double z_m) {
    features::SadOptions so = options.sad;
    so.min_depth_m = std::max(so.min_depth_m, 0.6 * z_m);
    so.max_depth_m = std::min(so.max_depth_m, 1.6 * z_m);
    const double h = so.half_window_px + 1;
    grey_rect(left_bgr, lg, q_px.x() - h, q_px.x() + h, q_px.y() - h, q_px.y() + h);
    if (so.max_depth_m <= so.min_depth_m) return so;
    // The right curve's box between the depth limits (u and v are monotonic in depth for a
    // near-parallel rig; sampled at a few depths for the distortion's bend). Whole rows if a
    // sample does not project (the box would not be known to hold the curve).
    const auto ray = rig.left.unproject(q_px);
    if (!ray) return so;
    double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
    bool all_projected = true;
    for (int k = 0; k <= 8; ++k) {
      const double depth = so.min_depth_m + (so.max_depth_m - so.min_depth_m) * k / 8.0;
      if (const auto q =
              rig.right.project_if_in_front(rig.T_right_left * (*ray * (depth / ray->z())))) {
        u_lo = std::min(u_lo, q->x());
        u_hi = std::max(u_hi, q->x());
        v_lo = std::min(v_lo, q->y());
        v_hi = std::max(v_hi, q->y());
      } else {
        all_projected = false;
      }
    }
    if (!all_projected) {
      u_lo = 0;
      u_hi = right_bgr.cols;
    }
    if (v_hi >= v_lo) grey_rect(right_bgr, rg, u_lo - h, u_hi + h, v_lo - h, v_hi + h);
    return so;
  };
  struct Match {
    Eigen::Vector2d q_right_px;
    StereoPoint point;
  };
  auto match = [&](const Eigen::Vector2d& q_px, double z_m) -> std::optional<Match> {
    const features::SadOptions so = sad_roi(q_px, z_m);
    if (so.max_depth_m <= so.min_depth_m) return std::nullopt;
    const auto m = features::match_point_sad(rig, lg, rg, q_px, so);
    if (!m || m->at_search_limit) return std::nullopt;
    const auto t = triangulate_linear(rig, q_px, m->q_right_px);
    if (!t) return std::nullopt;
    return Match{m->q_right_px, *t};
  };
  std::array<std::optional<StereoPoint>, 2> tri;
  std::array<Eigen::Vector2d, 2> q_right;
  for (int e = 0; e < 2; ++e) {
    const auto m = match(ends_px[e], fc.endpoints_left_m[e].z());
    if (!m) continue;
    q_right[e] = m->q_right_px;
    obs.endpoints_right_px[e] = m->q_right_px;
    tri[e] = m->point;
  }
  grey.clear_used();
  obs.timing.matching_ms = ms_since(t0);
  // Both ends matched but triangulated well off the floor, beyond what a matching error explains
  // (5σ of the height for a match off by matching_sigma_px): the edge is not where a stair meets
  // the floor — something of the colour standing on the floor with an edge above, seen from a rig
  // whose ground plane is wrong, or no stair. The floor constraint alone would report it with the
  // floor's precision. (A real image pair, Middlebury Aloe with an orange hue range: its flower
  // pot, 0.30 m "step", 1.7 mm σ.)
  // Not for a partial view: an end at the image border is no corner, and a match along a straight
  // edge there can put it anywhere.
  if (tri[0] && tri[1] && !obs.partial) {
    double off_mm[2];
    bool off_floor = true;
    for (int e = 0; e < 2; ++e) {
      const double h = rig.ground->signed_distance_m(tri[e]->p_left);
      auto qr = q_right[e];
      qr.x() += options.matching_sigma_px;
      const auto t2 = triangulate_linear(rig, ends_px[e], qr);
      const double sigma_h = t2 ? std::abs(rig.ground->signed_distance_m(t2->p_left) - h) : 1e300;
      off_floor = off_floor && std::abs(h) > std::max(options.max_baseline_height_m, 5 * sigma_h);
      off_mm[e] = h * 1000;
    }
    if (off_floor) {
      std::string why = "the baseline's end points triangulate ";
      why += std::to_string(std::lround(off_mm[0]));
      why += " mm and ";
      why += std::to_string(std::lround(off_mm[1]));
      why +=
          " mm from the floor plane: not where a stair meets the floor (or the rig's ground_plane "
          "is wrong)";
      return not_found(why);
    }
  }
  if (tri[0] && tri[1] &&
      std::abs(rig.ground->signed_distance_m(tri[0]->p_left)) < options.max_baseline_height_m &&
      std::abs(rig.ground->signed_distance_m(tri[1]->p_left)) < options.max_baseline_height_m) {
    StairEstimate te;
    te.endpoints_left_m = {tri[0]->p_left, tri[1]->p_left};
    // Distance and yaw of the triangulated end points projected on the floor.
    const auto tm = measure_floor_line(*rig.ground, te.endpoints_left_m[0], te.endpoints_left_m[1]);
    te.distance_m = tm.distance_m;
    te.yaw_deg = tm.yaw_deg;
    if (top)
      te.step_height_m = height_on_riser(rig, te.endpoints_left_m[0], te.endpoints_left_m[1], *top);
    // 1σ: each right match moved by matching_sigma_px along u, effects added in quadrature.
    double vd = 0, vy = 0, vh = 0;
    for (int e = 0; e < 2; ++e) {
      auto qr = q_right[e];
      qr.x() += options.matching_sigma_px;
      const auto t2 = triangulate_linear(rig, ends_px[e], qr);
      if (!t2) continue;
      auto pts2 = te.endpoints_left_m;
      pts2[e] = t2->p_left;
      const auto m2 = measure_floor_line(*rig.ground, pts2[0], pts2[1]);
      vd += std::pow(m2.distance_m - tm.distance_m, 2);
      vy += std::pow(m2.yaw_deg - tm.yaw_deg, 2);
      if (te.step_height_m)
        if (const auto h2 = height_on_riser(rig, pts2[0], pts2[1], *top))
          vh += std::pow(*h2 - *te.step_height_m, 2);
    }
    // The height also cuts the riser plane with the riser top, whose error the floor constraint
    // shares (the fusion below treats the two as independent; the floor constraint's far smaller
    // σ dominates it, so the shared part is counted about once).
    if (te.step_height_m)
      for (const auto& T : top_perturbed)
        if (const auto h2 = height_on_riser(rig, te.endpoints_left_m[0], te.endpoints_left_m[1], T))
          vh += std::pow(*h2 - *te.step_height_m, 2);
    obs.triangulation_sigma.distance_m = std::sqrt(vd);
    obs.triangulation_sigma.yaw_deg = std::sqrt(vy);
    if (te.step_height_m) obs.triangulation_sigma.step_height_m = std::sqrt(vh);
    obs.triangulation = te;
  }

  // Combined: inverse-variance weighting of the two methods (floor constraint alone if the
  // triangulation failed). End points: those of the floor constraint (the more precise method).
  auto fuse = [](double a, double sa, double b, double sb, double& s) {
    const double wa = 1.0 / std::max(sa * sa, 1e-18), wb = 1.0 / std::max(sb * sb, 1e-18);
    s = std::sqrt(1.0 / (wa + wb));
    return (wa * a + wb * b) / (wa + wb);
  };
  obs.combined = fc;
  obs.uncertainty = obs.floor_constraint_sigma;
  if (obs.triangulation) {
    const auto& te = *obs.triangulation;
    const auto& sf = obs.floor_constraint_sigma;
    const auto& st = obs.triangulation_sigma;
    obs.combined.distance_m = fuse(fc.distance_m, sf.distance_m, te.distance_m, st.distance_m,
                                   obs.uncertainty.distance_m);
    obs.combined.yaw_deg =
        fuse(fc.yaw_deg, sf.yaw_deg, te.yaw_deg, st.yaw_deg, obs.uncertainty.yaw_deg);
    if (fc.step_height_m && te.step_height_m && sf.step_height_m && st.step_height_m) {
      double s = 0;
      obs.combined.step_height_m =
          fuse(*fc.step_height_m, *sf.step_height_m, *te.step_height_m, *st.step_height_m, s);
      obs.uncertainty.step_height_m = s;
    }
  }
  obs.found = true;
  obs.timing.total_ms = ms_since(t_start);
  return obs;
}

cv::Mat draw_stair_overlay(const cv::Mat& left_bgr, const StairObservation& obs) {
  cv::Mat out = left_bgr.clone();
  auto pt = [](const Eigen::Vector2d& q) { return cv::Point2d(q.x(), q.y()); };
  if (!obs.candidate_px.empty()) cv::rectangle(out, obs.candidate_px, cv::Scalar(255, 255, 0), 1);
  for (const auto& l : obs.family_lines_px)
    cv::line(out, pt(l.a), pt(l.b), cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
  if (obs.riser_top_px)
    cv::line(out, pt(obs.riser_top_px->a), pt(obs.riser_top_px->b), cv::Scalar(0, 255, 255), 2,
             cv::LINE_AA);
  if (obs.baseline_px) {
    cv::line(out, pt(obs.baseline_px->a), pt(obs.baseline_px->b), cv::Scalar(0, 0, 255), 2,
             cv::LINE_AA);
    cv::circle(out, pt(obs.baseline_px->a), 5, cv::Scalar(255, 0, 0), 2, cv::LINE_AA);
    cv::circle(out, pt(obs.baseline_px->b), 5, cv::Scalar(255, 0, 0), 2, cv::LINE_AA);
  }
  char buf[160];
  if (obs.found) {
    std::snprintf(
        buf, sizeof buf, "stair: %.3f m  yaw %.2f deg  step %s%s", obs.combined.distance_m,
        obs.combined.yaw_deg,
        obs.combined.step_height_m
            ? (std::to_string(static_cast<int>(std::lround(*obs.combined.step_height_m * 1000))) +
               " mm")
                  .c_str()
            : "n/a",
        obs.partial ? "  (partial)" : "");
  } else {
    std::snprintf(buf, sizeof buf, "no stair: %s", obs.reason.c_str());
  }
  cv::putText(out, buf, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(out, buf, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return out;
}

}  // namespace stereoguide::stairs
