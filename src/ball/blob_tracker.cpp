#include "stereoguide/ball/blob_tracker.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::ball {
namespace {

std::optional<BlobCandidate> candidate_from_contour(const std::vector<cv::Point>& contour,
                                                    cv::Point offset,
                                                    const BlobSearchOptions& options) {
  if (contour.size() < 5) return std::nullopt;
  const double area = cv::contourArea(contour);
  if (area < options.min_area_px) return std::nullopt;
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(contour.size());
  for (const auto& p : contour) pts.emplace_back(p.x, p.y);
  const auto fitted = fit_ellipse(pts);  // cv::fitEllipse's estimator, without its SVD
  const cv::RotatedRect e = fitted ? *fitted : cv::fitEllipse(contour);
  const double a = 0.5 * std::max(e.size.width, e.size.height),
               b = 0.5 * std::min(e.size.width, e.size.height);
  if (!(b > 0.5) || a / b > options.max_aspect) return std::nullopt;
  BlobCandidate c;
  c.center_px = {e.center.x + offset.x, e.center.y + offset.y};
  c.radius_px = 0.5 * (a + b);
  c.area_px = area;
  c.fill_ratio = area / (kPi * a * b);
  c.box = cv::boundingRect(contour) + offset;
  if (c.fill_ratio < options.min_fill_ratio) return std::nullopt;
  return c;
}

std::vector<BlobCandidate> candidates_from_mask(const cv::Mat& mask, cv::Point offset,
                                                const BlobSearchOptions& options) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<BlobCandidate> out;
  for (const auto& contour : contours) {
    if (auto c = candidate_from_contour(contour, offset, options)) out.push_back(*c);
  }
  std::sort(out.begin(), out.end(),
            [](const BlobCandidate& x, const BlobCandidate& y) { return x.area_px > y.area_px; });
  if (static_cast<int>(out.size()) > options.max_candidates) out.resize(options.max_candidates);
  return out;
}

// Kåsa algebraic circle fit: u² + v² + D u + E v + F = 0 in least squares.
std::optional<std::pair<Eigen::Vector2d, double>> fit_circle(
    const std::vector<Eigen::Vector2d>& pts) {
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

// Approximate distance of p from the ellipse: (ρ − 1)·√(a b) with ρ the ellipse's radial
// coordinate. The rotation is set up once per ellipse (it is evaluated on every edge point).
class EllipseDistance {
 public:
  explicit EllipseDistance(const cv::RotatedRect& e)
      : cx_(e.center.x),
        cy_(e.center.y),
        a_(0.5 * e.size.width),
        b_(0.5 * e.size.height),
        sqrt_ab_(std::sqrt(a_ * b_)) {
    const double t = e.angle * kPi / 180.0;
    c_ = std::cos(t);
    s_ = std::sin(t);
  }
  double operator()(const Eigen::Vector2d& p) const {
    const double dx = p.x() - cx_, dy = p.y() - cy_;
    const double x = c_ * dx + s_ * dy, y = -s_ * dx + c_ * dy;
    const double rho = std::sqrt((x / a_) * (x / a_) + (y / b_) * (y / b_));
    return (rho - 1.0) * sqrt_ab_;
  }

 private:
  double cx_, cy_, a_, b_, sqrt_ab_, c_ = 1, s_ = 0;
};

// The direct fit always returns an ellipse (a short arc can make the least-squares conic a
// hyperbola): the rare fallback when fit_ellipse finds none.
cv::RotatedRect fit_ellipse_fallback(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<cv::Point2f> cv_pts;
  cv_pts.reserve(pts.size());
  for (const auto& p : pts)
    cv_pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return cv::fitEllipseDirect(cv_pts);
}

}  // namespace

std::optional<cv::RotatedRect> fit_ellipse(const std::vector<Eigen::Vector2d>& pts) {
  const auto n = pts.size();
  if (n < 6) return std::nullopt;
  // Centre and scale the points (mean |x| + |y| → 100/n, as OpenCV does) so that the normal
  // equations hold numbers of similar size whatever the ellipse's position and size.
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(n);
  double l1 = 0;
  for (const auto& p : pts) l1 += (p - c).cwiseAbs().sum();
  if (!(l1 > 0)) return std::nullopt;
  const double scale = 100.0 / l1;
  // 1. Conic with the constant fixed: A x² + B y² + C xy − D x − E y = −1 (× 10⁴ in OpenCV, which
  //    does not change the solution's geometry), least squares on the 5×5 normal equations.
  // The normal matrix holds the 12 moments of degree 2–4 of the points: accumulated once each.
  double x4 = 0, x3y = 0, x2y2 = 0, xy3 = 0, y4 = 0, x3 = 0, x2y = 0, xy2 = 0, y3 = 0, x2 = 0,
         xy = 0, y2 = 0;
  double sx = 0, sy = 0;
  for (const auto& p0 : pts) {
    const double x = (p0.x() - c.x()) * scale, y = (p0.y() - c.y()) * scale;
    const double xx = x * x, yy = y * y, xyv = x * y;
    x4 += xx * xx, x3y += xx * xyv, x2y2 += xx * yy, xy3 += xyv * yy, y4 += yy * yy;
    x3 += xx * x, x2y += xx * y, xy2 += x * yy, y3 += yy * y;
    x2 += xx, xy += xyv, y2 += yy, sx += x, sy += y;
  }
  // row = (−x², −y², −xy, x, y): N = Σ row rowᵀ, rhs = Σ row.
  Eigen::Matrix<double, 5, 5> N;
  N << x4, x2y2, x3y, -x3, -x2y, x2y2, y4, xy3, -xy2, -y3, x3y, xy3, x2y2, -x2y, -xy2, -x3, -xy2,
      -x2y, x2, xy, -x2y, -y3, -xy2, xy, y2;
  Eigen::Matrix<double, 5, 1> rhs;
  rhs << -x2, -y2, -xy, sx, sy;
  const Eigen::LDLT<Eigen::Matrix<double, 5, 5>> ldlt(N);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-14)) return std::nullopt;
  const Eigen::Matrix<double, 5, 1> g = ldlt.solve(rhs);
  // 2. Centre: the conic's gradient vanishes, [2A, C; C, 2B] x0 = (D, E).
  Eigen::Matrix2d Q;
  Q << 2 * g(0), g(2), g(2), 2 * g(1);
  // An ellipse, not a parabola or hyperbola (a short arc can fit those): det Q = 4AB − C² > 0.
  if (!(Q.determinant() > 1e-12 * Q.squaredNorm())) return std::nullopt;
  const Eigen::Vector2d x0 = Q.fullPivLu().solve(Eigen::Vector2d(g(3), g(4)));
  if (!x0.allFinite()) return std::nullopt;
  // 3. Quadratic part refitted with the centre fixed: A x² + B y² + C xy = 1 about x0; the
  //    semi-axes are 1/√λ of [[A, C/2], [C/2, B]].
  double d4x = 0, d3x1y = 0, d2x2y = 0, d1x3y = 0, d4y = 0, d2x = 0, d2y = 0, dxy = 0;
  for (const auto& p0 : pts) {
    const double x = (p0.x() - c.x()) * scale - x0.x(), y = (p0.y() - c.y()) * scale - x0.y();
    const double xx = x * x, yy = y * y, xyv = x * y;
    d4x += xx * xx, d3x1y += xx * xyv, d2x2y += xx * yy, d1x3y += xyv * yy, d4y += yy * yy;
    d2x += xx, d2y += yy, dxy += xyv;
  }
  // row = (x², y², xy) about the centre.
  Eigen::Matrix3d N3;
  N3 << d4x, d2x2y, d3x1y, d2x2y, d4y, d1x3y, d3x1y, d1x3y, d2x2y;
  const Eigen::Vector3d rhs3(d2x, d2y, dxy);
  const Eigen::Vector3d q = N3.ldlt().solve(rhs3);
  Eigen::Matrix2d Qc;
  Qc << q(0), q(2) / 2, q(2) / 2, q(1);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> qs(Qc);
  const Eigen::Vector2d lambda = qs.eigenvalues();
  if (!q.allFinite() || !(lambda(0) > 0) || !(lambda(1) > 0)) return std::nullopt;
  const double ax0 = 1.0 / (std::sqrt(lambda(0)) * scale),
               ax1 = 1.0 / (std::sqrt(lambda(1)) * scale);
  if (!std::isfinite(ax0) || !std::isfinite(ax1) || std::max(ax0, ax1) > 1e6) return std::nullopt;
  const Eigen::Vector2d e0 = qs.eigenvectors().col(0);
  const Eigen::Vector2d centre = x0 / scale + c;
  return cv::RotatedRect(
      cv::Point2f(static_cast<float>(centre.x()), static_cast<float>(centre.y())),
      cv::Size2f(static_cast<float>(2 * ax0), static_cast<float>(2 * ax1)),
      static_cast<float>(std::atan2(e0.y(), e0.x()) * 180.0 / kPi));
}

std::vector<BlobCandidate> find_blobs(const ColorModel& model, const cv::Mat& bgr,
                                      const cv::Rect& roi, const BlobSearchOptions& options) {
  const cv::Rect r = roi & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (r.area() == 0) return {};
  return candidates_from_mask(model.mask(bgr, r), r.tl(), options);
}

std::optional<BlobCandidate> camshift_step(const ColorModel& model, const cv::Mat& bgr,
                                           const cv::Rect& window,
                                           const BlobSearchOptions& options) {
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const cv::Rect search = cv::Rect(window.x - window.width / 2, window.y - window.height / 2,
                                   2 * window.width, 2 * window.height) &
                          image;
  cv::Rect local = (window & image) - search.tl();
  if (search.area() == 0 || local.area() == 0) return std::nullopt;
  const cv::Mat likelihood = model.likelihood(bgr, search);
  // cv::CamShift (Bradski 1998): mean-shift of the window to the likelihood centroid (≤ 10
  // iterations or a move < 0.5 px), then the window resized from the zeroth moment.
  const cv::RotatedRect box =
      cv::CamShift(likelihood, local,
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 10, 0.5));
  local &= cv::Rect(0, 0, likelihood.cols, likelihood.rows);
  if (!(box.size.area() > 0) || local.area() == 0 ||
      cv::sum(likelihood(local))[0] / 255.0 < options.min_area_px)
    return std::nullopt;
  const cv::Point2d c_local(box.center.x, box.center.y);
  auto candidates =
      candidates_from_mask(model.mask_from_likelihood(likelihood), search.tl(), options);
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
                                           const Eigen::Vector2d& seed_center_px,
                                           double seed_radius_px, const EdgeOptions& o) {
  SG_EXPECTS(bgr.type() == CV_8UC3 && seed_radius_px > 0);
  const double r0 = seed_radius_px;
  const double s_hi = o.search_hi * r0 + 2 + o.edge_half_px + 1;
  const int half = static_cast<int>(std::ceil(s_hi)) + 2;
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const cv::Rect roi = cv::Rect(static_cast<int>(std::floor(seed_center_px.x())) - half,
                                static_cast<int>(std::floor(seed_center_px.y())) - half,
                                2 * half + 2, 2 * half + 2) &
                       image;
  if (roi.area() == 0) return std::nullopt;
  // Contrast w · (B, G, R) in float, one pass over the ROI (what convertTo + cv::transform gave).
  cv::Mat contrast(roi.size(), CV_32FC1);
  {
    const auto& w = model.contrast_weights_bgr();
    const float w0 = static_cast<float>(w[0]), w1 = static_cast<float>(w[1]),
                w2 = static_cast<float>(w[2]);
    const cv::Mat src = bgr(roi);
    for (int y = 0; y < src.rows; ++y) {
      const uchar* p = src.ptr<uchar>(y);
      float* o = contrast.ptr<float>(y);
      int x = 0;
#if CV_SIMD128
      const cv::v_float32x4 vw0 = cv::v_setall_f32(w0), vw1 = cv::v_setall_f32(w1),
                            vw2 = cv::v_setall_f32(w2);
      auto to_f32 = [](const cv::v_uint8x16& c, cv::v_float32x4(&out)[4]) {
        cv::v_uint16x8 h0, h1;
        cv::v_expand(c, h0, h1);
        cv::v_uint32x4 q0, q1, q2, q3;
        cv::v_expand(h0, q0, q1);
        cv::v_expand(h1, q2, q3);
        out[0] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q0));
        out[1] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q1));
        out[2] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q2));
        out[3] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q3));
      };
      for (; x + 16 <= src.cols; x += 16, p += 48) {
        cv::v_uint8x16 b, g, r;
        cv::v_load_deinterleave(p, b, g, r);
        cv::v_float32x4 fb[4], fg[4], fr[4];
        to_f32(b, fb);
        to_f32(g, fg);
        to_f32(r, fr);
        for (int k = 0; k < 4; ++k)
          cv::v_store(o + x + 4 * k, vw0 * fb[k] + vw1 * fg[k] + vw2 * fr[k]);
      }
#endif
      for (; x < src.cols; ++x, p += 3) o[x] = w0 * p[0] + w1 * p[1] + w2 * p[2];
    }
  }
  if (o.smooth_sigma_px > 0) cv::GaussianBlur(contrast, contrast, cv::Size(), o.smooth_sigma_px);
  const cv::Point tl = roi.tl();
  // Valid sample positions: inside the image by border_margin_px.
  const double u_min = o.border_margin_px - 0.5, v_min = o.border_margin_px - 0.5;
  const double u_max = bgr.cols - 0.5 - o.border_margin_px,
               v_max = bgr.rows - 0.5 - o.border_margin_px;

  const int n_rays = std::clamp(static_cast<int>(std::lround(o.rays_per_px * 2 * kPi * r0)),
                                o.min_rays, o.max_rays);
  BlobObservation obs;
  obs.edge_px.reserve(static_cast<std::size_t>(n_rays));
  // A sample position is valid inside the image by border_margin_px and where the bilinear
  // neighbourhood lies in the contrast ROI. Both are rectangles, so a segment of a ray is valid
  // iff its two ends are: one test per ray instead of one per sample.
  const double x_lo = std::max(u_min, static_cast<double>(tl.x)),
               y_lo = std::max(v_min, static_cast<double>(tl.y));
  const double x_hi = u_max, y_hi = v_max;
  const double x_end = tl.x + contrast.cols - 1.0, y_end = tl.y + contrast.rows - 1.0;  // exclusive
  auto valid = [&](double u, double v) {
    return u >= x_lo && v >= y_lo && u <= x_hi && v <= y_hi && u < x_end && v < y_end;
  };
  auto sample_at = [&](double u, double v) {  // bilinear; precondition valid(u, v)
    const double x = u - tl.x, y = v - tl.y;
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);  // x, y ≥ 0: truncation = floor
    const double fx = x - x0, fy = y - y0;
    const float* r0p = contrast.ptr<float>(y0) + x0;
    const float* r1p = contrast.ptr<float>(y0 + 1) + x0;
    return (1 - fy) * ((1 - fx) * r0p[0] + fx * r0p[1]) + fy * ((1 - fx) * r1p[0] + fx * r1p[1]);
  };
  const float* base = contrast.ptr<float>(0);
  const std::size_t stride = contrast.step1();
  const int x0_max = contrast.cols - 2, y0_max = contrast.rows - 2;
  const double step = 0.5, fine = 0.25;
  const double s_lo = std::max(0.3 * r0, o.search_lo * r0 - o.edge_half_px);
  const int n_coarse = static_cast<int>(std::floor((s_hi - s_lo) / step + 1e-9)) + 1;
  const double s_last = s_lo + (n_coarse - 1) * step;
  const double g_lo = o.search_lo * r0,
               g_hi = o.search_hi * r0 + 2;  // where the steepest drop may lie
  std::vector<float> profile(static_cast<std::size_t>(n_coarse));
  // Profile indices whose central difference is searched (only their neighbours are sampled; the
  // whole range [s_lo, s_last] still decides whether a ray left the image).
  int i_first = n_coarse, i_last = -1;
  for (int i = 1; i + 1 < n_coarse; ++i) {
    const double s = s_lo + i * step;
    if (s < g_lo || s > g_hi) continue;
    i_first = std::min(i_first, i);
    i_last = std::max(i_last, i);
  }
  const double cu0 = seed_center_px.x(), cv0 = seed_center_px.y();
  for (int k = 0; k < n_rays; ++k) {
    const double th = 2 * kPi * k / n_rays;
    const double cu = std::cos(th), sv = std::sin(th);
    auto at = [&](double s) -> std::optional<double> {
      const double u = cu0 + s * cu, v = cv0 + s * sv;
      if (!valid(u, v)) return std::nullopt;
      return sample_at(u, v);
    };
    // Coarse profile over the search range; a ray that leaves the image there is dropped.
    if (!valid(cu0 + s_lo * cu, cv0 + s_lo * sv) || !valid(cu0 + s_last * cu, cv0 + s_last * sv)) {
      obs.touches_border = true;
      continue;
    }
    if (i_first > i_last) continue;
    {
      // The coarse profile only locates the steepest drop (the edge itself comes from the fine
      // walk below, in double): single precision and incremental positions suffice here, and are
      // ≈ 10 % of the whole step faster. The clamp keeps float rounding at a segment end that
      // touches the ROI's last column or row inside the buffer.
      const float du = static_cast<float>(step * cu), dv = static_cast<float>(step * sv);
      const double s0 = s_lo + (i_first - 1) * step;
      float x = static_cast<float>(cu0 + s0 * cu - tl.x),
            y = static_cast<float>(cv0 + s0 * sv - tl.y);
      for (int i = i_first - 1; i <= i_last + 1; ++i, x += du, y += dv) {
        const int x0 = std::clamp(static_cast<int>(x), 0, x0_max),
                  y0 = std::clamp(static_cast<int>(y), 0, y0_max);
        const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
        const float* r0p = base + static_cast<std::size_t>(y0) * stride + x0;
        const float* r1p = r0p + stride;
        profile[static_cast<std::size_t>(i)] =
            (1 - fy) * ((1 - fx) * r0p[0] + fx * r0p[1]) + fy * ((1 - fx) * r1p[0] + fx * r1p[1]);
      }
    }
    // Steepest drop (central difference) inside [lo·r, hi·r + 2].
    int best = -1;
    double best_grad = 0;
    for (int i = i_first; i <= i_last; ++i) {
      const double g =
          profile[static_cast<std::size_t>(i + 1)] - profile[static_cast<std::size_t>(i - 1)];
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
    obs.edge_px.emplace_back(cu0 + *edge_s * cu, cv0 + *edge_s * sv);
  }
  if (static_cast<int>(obs.edge_px.size()) < o.min_edges) return std::nullopt;

  // Gross outliers (another object touching the ball, texture) against a circle fit.
  const auto circle = fit_circle(obs.edge_px);
  if (!circle) return std::nullopt;
  {
    std::vector<double> res;
    for (const auto& p : obs.edge_px)
      res.push_back(std::abs((p - circle->first).norm() - circle->second));
    const double thr = std::max(3.0 * 1.4826 * median_of(res), 1.0);
    std::vector<Eigen::Vector2d> kept;
    for (std::size_t i = 0; i < res.size(); ++i)
      if (res[i] <= thr) kept.push_back(obs.edge_px[i]);
    obs.edge_px = std::move(kept);
  }
  if (static_cast<int>(obs.edge_px.size()) < std::max(o.min_edges, 6)) return std::nullopt;
  {
    const auto e = fit_ellipse(obs.edge_px);
    obs.ellipse = e ? *e : fit_ellipse_fallback(obs.edge_px);
  }
  {  // second pass against the ellipse
    std::vector<double> res;
    const EllipseDistance distance(obs.ellipse);
    for (const auto& p : obs.edge_px) res.push_back(std::abs(distance(p)));
    const double thr = std::max(3.0 * 1.4826 * median_of(res), 0.5);
    std::vector<Eigen::Vector2d> kept;
    for (std::size_t i = 0; i < res.size(); ++i)
      if (res[i] <= thr) kept.push_back(obs.edge_px[i]);
    if (kept.size() != obs.edge_px.size() &&
        static_cast<int>(kept.size()) >= std::max(o.min_edges, 6)) {
      const auto e = fit_ellipse(kept);
      obs.ellipse = e ? *e : fit_ellipse_fallback(kept);
      obs.edge_px = std::move(kept);
    }
  }
  if (!(obs.ellipse.size.width > 0 && obs.ellipse.size.height > 0)) return std::nullopt;
  double ss = 0;
  const EllipseDistance distance(obs.ellipse);
  for (const auto& p : obs.edge_px) ss += std::pow(distance(p), 2);
  obs.fit_rms_px = std::sqrt(ss / static_cast<double>(obs.edge_px.size()));
  obs.center_px = {obs.ellipse.center.x, obs.ellipse.center.y};
  obs.radius_px = 0.25 * (obs.ellipse.size.width + obs.ellipse.size.height);
  obs.coverage = static_cast<double>(obs.edge_px.size()) / n_rays;
  return obs;
}

}  // namespace stereoguide::ball
