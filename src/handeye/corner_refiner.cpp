#include "stereoguide/handeye/corner_refiner.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace stereoguide::handeye {

namespace {

struct EdgePoint {
  Eigen::Vector2d q;  // full-image pixels
  Eigen::Vector2d n;  // unit gradient direction
  double mag;
};

float bilinear(const cv::Mat& m, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= m.cols || y0 + 1 >= m.rows) return 0.f;
  const double ax = x - x0, ay = y - y0;
  const float* r0 = m.ptr<float>(y0);
  const float* r1 = m.ptr<float>(y0 + 1);
  return static_cast<float>((1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x0 + 1]) +
                            ay * ((1 - ax) * r1[x0] + ax * r1[x0 + 1]));
}

std::vector<EdgePoint> edge_points(const cv::Mat& patch, const cv::Rect& rect,
                                   const CornerRefineOptions& o) {
  cv::Mat grey;
  if (patch.channels() == 3) {
    cv::cvtColor(patch, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = patch;
  }
  grey.convertTo(grey, CV_32F);
  cv::Mat gx, gy, mag;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  cv::magnitude(gx, gy, mag);
  double max_mag = 0;
  cv::minMaxLoc(mag, nullptr, &max_mag);
  const double thr = std::max(o.min_gradient, o.relative_threshold * max_mag);
  std::vector<EdgePoint> pts;
  for (int y = 2; y < mag.rows - 2; ++y) {
    for (int x = 2; x < mag.cols - 2; ++x) {
      const float m0 = mag.at<float>(y, x);
      if (m0 < thr) continue;
      const Eigen::Vector2d n(gx.at<float>(y, x) / m0, gy.at<float>(y, x) / m0);
      const float mm = bilinear(mag, x - n.x(), y - n.y());
      const float mp = bilinear(mag, x + n.x(), y + n.y());
      if (m0 < mm || m0 < mp) continue;
      const double den = mm - 2.0 * m0 + mp;
      double off = den < 0 ? 0.5 * (mm - mp) / den : 0.0;
      off = std::clamp(off, -0.5, 0.5);
      pts.push_back({Eigen::Vector2d(x + rect.x, y + rect.y) + off * n, n, m0});
    }
  }
  return pts;
}

struct Line {
  Eigen::Vector2d n;  // unit normal
  double c;           // n·q = c
  double rms;
  double wsum;
  int count;
  Eigen::Vector2d dir() const { return {-n.y(), n.x()}; }
};

std::optional<Line> fit_weighted(const std::vector<const EdgePoint*>& pts) {
  if (pts.size() < 2) return std::nullopt;
  double W = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const EdgePoint* p : pts) {
    W += p->mag;
    mean += p->mag * p->q;
  }
  mean /= W;
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const EdgePoint* p : pts) {
    const Eigen::Vector2d d = p->q - mean;
    C += p->mag * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
  const Eigen::Vector2d n = es.eigenvectors().col(0);  // smallest eigenvalue: normal
  Line l{n, n.dot(mean), 0, W, static_cast<int>(pts.size())};
  double ss = 0;
  for (const EdgePoint* p : pts) ss += std::pow(n.dot(p->q) - l.c, 2);
  l.rms = std::sqrt(ss / pts.size());
  return l;
}

// Fit, drop points more than max(1 px, 3 rms) off, refit.
std::optional<Line> robust_fit(std::vector<const EdgePoint*> pts, int min_points) {
  for (int pass = 0; pass < 2; ++pass) {
    if (static_cast<int>(pts.size()) < min_points) return std::nullopt;
    const std::optional<Line> l = fit_weighted(pts);
    if (!l) return std::nullopt;
    if (pass == 1) return l;
    const double gate = std::max(1.0, 3.0 * l->rms);
    std::vector<const EdgePoint*> kept;
    for (const EdgePoint* p : pts)
      if (std::abs(l->n.dot(p->q) - l->c) <= gate) kept.push_back(p);
    pts = std::move(kept);
  }
  return std::nullopt;
}

}  // namespace

CornerOutcome refine_corner(const cv::Mat& patch, const cv::Rect& rect,
                            const Eigen::Vector2d& guess_px, const CornerRefineOptions& o) {
  if (patch.empty()) return {std::nullopt, CornerFailure::no_edges};
  const std::vector<EdgePoint> pts = edge_points(patch, rect, o);
  if (static_cast<int>(pts.size()) < 2 * o.min_points_per_edge)
    return {std::nullopt, CornerFailure::no_edges};
  Eigen::Vector2d c = guess_px;
  CornerEstimate est;
  for (int it = 0; it < o.iterations; ++it) {
    std::vector<const EdgePoint*> sel;
    for (const EdgePoint& p : pts) {
      const double r = (p.q - c).norm();
      if (r >= o.exclusion_radius_px && r <= o.fit_radius_px) sel.push_back(&p);
    }
    if (static_cast<int>(sel.size()) < 2 * o.min_points_per_edge)
      return {std::nullopt, CornerFailure::no_edges};
    // 2-means on doubled angles a = (cos 2θ, sin 2θ), weighted by magnitude.
    std::vector<Eigen::Vector2d> a(sel.size());
    std::size_t strongest = 0;
    for (std::size_t i = 0; i < sel.size(); ++i) {
      const Eigen::Vector2d& n = sel[i]->n;
      a[i] = Eigen::Vector2d(n.x() * n.x() - n.y() * n.y(), 2 * n.x() * n.y());
      if (sel[i]->mag > sel[strongest]->mag) strongest = i;
    }
    Eigen::Vector2d m0 = a[strongest], m1 = a[strongest];
    double far = -1;
    for (std::size_t i = 0; i < sel.size(); ++i) {
      const double d = (a[i] - m0).squaredNorm();
      if (d > far) {
        far = d;
        m1 = a[i];
      }
    }
    std::vector<int> label(sel.size(), 0);
    for (int k = 0; k < 8; ++k) {
      Eigen::Vector2d s0 = Eigen::Vector2d::Zero(), s1 = Eigen::Vector2d::Zero();
      for (std::size_t i = 0; i < sel.size(); ++i) {
        label[i] = (a[i] - m0).squaredNorm() <= (a[i] - m1).squaredNorm() ? 0 : 1;
        (label[i] == 0 ? s0 : s1) += sel[i]->mag * a[i];
      }
      if (s0.norm() > 0) m0 = s0.normalized();
      if (s1.norm() > 0) m1 = s1.normalized();
    }
    std::vector<const EdgePoint*> g0, g1;
    for (std::size_t i = 0; i < sel.size(); ++i) (label[i] == 0 ? g0 : g1).push_back(sel[i]);
    const std::optional<Line> l0 = robust_fit(g0, o.min_points_per_edge);
    const std::optional<Line> l1 = robust_fit(g1, o.min_points_per_edge);
    if (!l0 || !l1) return {std::nullopt, CornerFailure::one_edge_only};
    const double sin_angle = std::abs(l0->n.x() * l1->n.y() - l0->n.y() * l1->n.x());
    if (sin_angle < std::sin(o.min_edge_angle_rad))
      return {std::nullopt, CornerFailure::parallel_edges};
    Eigen::Matrix2d N;
    N << l0->n.transpose(), l1->n.transpose();
    const Eigen::Vector2d q = N.inverse() * Eigen::Vector2d(l0->c, l1->c);
    if (!q.allFinite() || (q - guess_px).norm() > o.fit_radius_px)
      return {std::nullopt, CornerFailure::moved_too_far};
    c = q;
    // Formal 1σ: each line's offset uncertainty rms/√N, propagated through the intersection.
    const double s0 = l0->rms / std::sqrt(static_cast<double>(l0->count));
    const double s1 = l1->rms / std::sqrt(static_cast<double>(l1->count));
    const Eigen::Matrix2d Ni = N.inverse();
    const Eigen::Matrix2d cov =
        Ni * Eigen::Vector2d(s0 * s0, s1 * s1).asDiagonal() * Ni.transpose();
    est.q_px = q;
    est.sigma_px = std::sqrt(0.5 * cov.trace());
    est.points = l0->count + l1->count;
    est.edge_dir_a = l0->dir();
    est.edge_dir_b = l1->dir();
  }
  return {est, std::nullopt};
}

const char* to_string(CornerFailure failure) {
  switch (failure) {
    case CornerFailure::no_edges:
      return "no_edges";
    case CornerFailure::one_edge_only:
      return "one_edge_only";
    case CornerFailure::parallel_edges:
      return "parallel_edges";
    case CornerFailure::moved_too_far:
      return "moved_too_far";
  }
  return "?";
}

}  // namespace stereoguide::handeye
