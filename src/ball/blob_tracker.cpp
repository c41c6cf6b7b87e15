#include "stereoguide/ball/blob_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "stereoguide/core/error.hpp"

namespace stereoguide::ball {
namespace {

std::optional<BlobCandidate> candidate_from_contour(const std::vector<cv::Point>& contour, cv::Point offset,
                                                    const BlobSearchOptions& options) {
  if (contour.size() < 5) return std::nullopt;
  const double area = cv::contourArea(contour);
  if (area < options.min_area_px) return std::nullopt;
  const cv::RotatedRect e = cv::fitEllipse(contour);
  const double a = 0.5 * std::max(e.size.width, e.size.height), b = 0.5 * std::min(e.size.width, e.size.height);
  if (!(b > 0.5) || a / b > options.max_aspect) return std::nullopt;
  BlobCandidate c;
  c.center_px = {e.center.x + offset.x, e.center.y + offset.y};
  c.radius_px = 0.5 * (a + b);
  c.area_px = area;
  c.fill_ratio = area / (std::numbers::pi * a * b);
  c.box = cv::boundingRect(contour) + offset;
  if (c.fill_ratio < options.min_fill_ratio) return std::nullopt;
  return c;
}

std::vector<BlobCandidate> candidates_from_mask(const cv::Mat& mask, cv::Point offset, const BlobSearchOptions& options) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<BlobCandidate> out;
  for (const auto& contour : contours) {
    if (auto c = candidate_from_contour(contour, offset, options)) out.push_back(*c);
  }
  std::sort(out.begin(), out.end(), [](const BlobCandidate& x, const BlobCandidate& y) { return x.area_px > y.area_px; });
  if (static_cast<int>(out.size()) > options.max_candidates) out.resize(options.max_candidates);
  return out;
}

// Bilinear sample of a CV_32F image at full-image pixel q (roi_tl = image position of img(0,0)).
std::optional<double> sample(const cv::Mat& img, const cv::Point& roi_tl, double u, double v) {
  const double x = u - roi_tl.x, y = v - roi_tl.y;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= img.cols || y0 + 1 >= img.rows) return std::nullopt;
  const double fx = x - x0, fy = y - y0;
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

// Kåsa algebraic circle fit: u² + v² + D u + E v + F = 0 in least squares.
std::optional<std::pair<Eigen::Vector2d, double>> fit_circle(const std::vector<Eigen::Vector2d>& pts) {
  if (pts.size() < 3) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& p0 : pts) {
    const Eigen::Vector2d p = p0 - mean;
    const Eigen::Vector3d row(p.x(), p.y(), 1.0);
    A += row * row.transpose();
    b -= row * p.squaredNorm();
  }
  const Eigen::Vector3d x = A.ldlt().solve(b);
  const Eigen::Vector2d c(-x(0) / 2, -x(1) / 2);
  const double r2 = c.squaredNorm() - x(2);
  if (!(r2 > 0) || !x.allFinite()) return std::nullopt;
  return std::make_pair(c + mean, std::sqrt(r2));
}

double median_of(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Approximate distance of p from the ellipse: (ρ − 1)·√(a b) with ρ the ellipse's radial coordinate.
double ellipse_distance(const cv::RotatedRect& e, const Eigen::Vector2d& p) {
  const double t = e.angle * std::numbers::pi / 180.0;
  const double dx = p.x() - e.center.x, dy = p.y() - e.center.y;
  const double x = std::cos(t) * dx + std::sin(t) * dy, y = -std::sin(t) * dx + std::cos(t) * dy;
  const double a = 0.5 * e.size.width, b = 0.5 * e.size.height;
  const double rho = std::sqrt((x / a) * (x / a) + (y / b) * (y / b));
  return (rho - 1.0) * std::sqrt(a * b);
}

cv::RotatedRect fit_ellipse(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<cv::Point2f> cv_pts;
  cv_pts.reserve(pts.size());
  for (const auto& p : pts) cv_pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return cv::fitEllipseDirect(cv_pts);
}

}  // namespace

std::vector<BlobCandidate> find_blobs(const ColorModel& model, const cv::Mat& bgr, const cv::Rect& roi,
                                      const BlobSearchOptions& options) {
  const cv::Rect r = roi & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (r.area() == 0) return {};
  return candidates_from_mask(model.mask(bgr, r), r.tl(), options);
}

std::optional<BlobCandidate> camshift_step(const ColorModel& model, const cv::Mat& bgr, const cv::Rect& window,
                                           const BlobSearchOptions& options) {
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const cv::Rect search =
      cv::Rect(window.x - window.width / 2, window.y - window.height / 2, 2 * window.width, 2 * window.height) & image;
  cv::Rect local = (window & image) - search.tl();
  if (search.area() == 0 || local.area() == 0) return std::nullopt;
  const cv::Mat likelihood = model.likelihood(bgr, search);
  // cv::CamShift (Bradski 1998): mean-shift of the window to the likelihood centroid (≤ 10
  // iterations or a move < 0.5 px), then the window resized from the zeroth moment.
  const cv::RotatedRect box =
      cv::CamShift(likelihood, local, cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 10, 0.5));
  local &= cv::Rect(0, 0, likelihood.cols, likelihood.rows);
  if (!(box.size.area() > 0) || local.area() == 0 || cv::sum(likelihood(local))[0] / 255.0 < options.min_area_px)
    return std::nullopt;
  const cv::Point2d c_local(box.center.x, box.center.y);
  auto candidates = candidates_from_mask(model.mask_from_likelihood(likelihood), search.tl(), options);
  const Eigen::Vector2d centre(c_local.x + search.x, c_local.y + search.y);
  std::optional<BlobCandidate> best;
  double best_d = 0;
  for (const auto& c : candidates) {
    const double d = (c.center_px - centre).norm() - c.radius_px;
    if (!best || d < best_d) {
      best = c;
      best_d = d;
    }
  }
  if (best && best_d > 0) return std::nullopt;  // the converged window holds no compact blob
  return best;
}

cv::Rect BlobObservation::window() const {
  const cv::Rect r = ellipse.boundingRect();
  const int grow = std::max(2, static_cast<int>(0.25 * radius_px));
  return {r.x - grow, r.y - grow, r.width + 2 * grow, r.height + 2 * grow};
}

std::optional<BlobObservation> refine_blob(const ColorModel& model, const cv::Mat& bgr,
                                           const Eigen::Vector2d& seed_center_px, double seed_radius_px,
                                           const EdgeOptions& o) {
  SG_EXPECTS(bgr.type() == CV_8UC3 && seed_radius_px > 0);
  const double r0 = seed_radius_px;
  const double s_hi = o.search_hi * r0 + 2 + o.edge_half_px + 1;
  const int half = static_cast<int>(std::ceil(s_hi)) + 2;
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const cv::Rect roi = cv::Rect(static_cast<int>(std::floor(seed_center_px.x())) - half,
                                static_cast<int>(std::floor(seed_center_px.y())) - half, 2 * half + 2, 2 * half + 2) &
                       image;
  if (roi.area() == 0) return std::nullopt;
  cv::Mat f, contrast;
  bgr(roi).convertTo(f, CV_32FC3);
  const auto& w = model.contrast_weights_bgr();
  cv::transform(f, contrast, cv::Matx13f(static_cast<float>(w[0]), static_cast<float>(w[1]), static_cast<float>(w[2])));
  if (o.smooth_sigma_px > 0) cv::GaussianBlur(contrast, contrast, cv::Size(), o.smooth_sigma_px);
  const cv::Point tl = roi.tl();
  // Valid sample positions: inside the image by border_margin_px.
  const double u_min = o.border_margin_px - 0.5, v_min = o.border_margin_px - 0.5;
  const double u_max = bgr.cols - 0.5 - o.border_margin_px, v_max = bgr.rows - 0.5 - o.border_margin_px;

  const int n_rays = std::clamp(static_cast<int>(std::lround(o.rays_per_px * 2 * std::numbers::pi * r0)), o.min_rays, o.max_rays);
  BlobObservation obs;
  std::vector<double> profile;
  const double step = 0.5, fine = 0.25;
  const double s_lo = std::max(0.3 * r0, o.search_lo * r0 - o.edge_half_px);
  for (int k = 0; k < n_rays; ++k) {
    const double th = 2 * std::numbers::pi * k / n_rays;
    const double cu = std::cos(th), sv = std::sin(th);
    auto at = [&](double s) -> std::optional<double> {
      const double u = seed_center_px.x() + s * cu, v = seed_center_px.y() + s * sv;
      if (u < u_min || v < v_min || u > u_max || v > v_max) return std::nullopt;
      return sample(contrast, tl, u, v);
    };
    // Coarse profile over the search range; steepest drop inside [lo·r, hi·r + 2].
    profile.clear();
    bool left_image = false;
    for (double s = s_lo; s <= s_hi; s += step) {
      const auto p = at(s);
      if (!p) {
        left_image = true;
        break;
      }
      profile.push_back(*p);
    }
    if (left_image) {
      obs.touches_border = true;
      continue;
    }
    int best = -1;
    double best_grad = 0;
    for (int i = 1; i + 1 < static_cast<int>(profile.size()); ++i) {
      const double s = s_lo + i * step;
      if (s < o.search_lo * r0 || s > o.search_hi * r0 + 2) continue;
      const double g = profile[i + 1] - profile[i - 1];
      if (best < 0 || g < best_grad) {
        best = i;
        best_grad = g;
      }
    }
    if (best < 0) continue;
    const double s_star = s_lo + best * step;
    const auto p_in = at(s_star - o.edge_half_px), p_out = at(s_star + o.edge_half_px);
    if (!p_in || !p_out || *p_in - *p_out < o.min_contrast) continue;
    const double level = 0.5 * (*p_in + *p_out);
    // Fine walk outward from the inside level to the first crossing of the half level.
    std::optional<double> edge_s;
    double prev_s = s_star - o.edge_half_px, prev_p = *p_in;
    for (double s = prev_s + fine; s <= s_star + o.edge_half_px + 1e-9; s += fine) {
      const auto p = at(s);
      if (!p) break;
      if (prev_p >= level && *p < level) {
        edge_s = prev_s + (prev_p - level) / (prev_p - *p) * fine;
        break;
      }
      prev_s = s;
      prev_p = *p;
    }
    if (!edge_s) continue;
    obs.edge_px.emplace_back(seed_center_px.x() + *edge_s * cu, seed_center_px.y() + *edge_s * sv);
  }
  if (static_cast<int>(obs.edge_px.size()) < o.min_edges) return std::nullopt;

  // Gross outliers (another object touching the ball, texture) against a circle fit.
  const auto circle = fit_circle(obs.edge_px);
  if (!circle) return std::nullopt;
  {
    std::vector<double> res;
    for (const auto& p : obs.edge_px) res.push_back(std::abs((p - circle->first).norm() - circle->second));
    const double thr = std::max(3.0 * 1.4826 * median_of(res), 1.0);
    std::vector<Eigen::Vector2d> kept;
    for (std::size_t i = 0; i < res.size(); ++i)
      if (res[i] <= thr) kept.push_back(obs.edge_px[i]);
    obs.edge_px = std::move(kept);
  }
  if (static_cast<int>(obs.edge_px.size()) < std::max(o.min_edges, 6)) return std::nullopt;
  obs.ellipse = fit_ellipse(obs.edge_px);
  {  // second pass against the ellipse
    std::vector<double> res;
    for (const auto& p : obs.edge_px) res.push_back(std::abs(ellipse_distance(obs.ellipse, p)));
    const double thr = std::max(3.0 * 1.4826 * median_of(res), 0.5);
    std::vector<Eigen::Vector2d> kept;
    for (std::size_t i = 0; i < res.size(); ++i)
      if (res[i] <= thr) kept.push_back(obs.edge_px[i]);
    if (kept.size() != obs.edge_px.size() && static_cast<int>(kept.size()) >= std::max(o.min_edges, 6)) {
      obs.edge_px = std::move(kept);
      obs.ellipse = fit_ellipse(obs.edge_px);
    }
  }
  if (!(obs.ellipse.size.width > 0 && obs.ellipse.size.height > 0)) return std::nullopt;
  double ss = 0;
  for (const auto& p : obs.edge_px) ss += std::pow(ellipse_distance(obs.ellipse, p), 2);
  obs.fit_rms_px = std::sqrt(ss / static_cast<double>(obs.edge_px.size()));
  obs.center_px = {obs.ellipse.center.x, obs.ellipse.center.y};
  obs.radius_px = 0.25 * (obs.ellipse.size.width + obs.ellipse.size.height);
  obs.coverage = static_cast<double>(obs.edge_px.size()) / n_rays;
  return obs;
}

}  // namespace stereoguide::ball
