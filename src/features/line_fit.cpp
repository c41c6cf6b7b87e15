#include "stereoguide/features/line_fit.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "stereoguide/core/error.hpp"

namespace stereoguide::features {

namespace {

// TLS line through `pts`: the normal is the eigenvector of the scatter matrix with the smallest
// eigenvalue; the line passes through the centroid.
void tls(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d& centroid,
         Eigen::Vector2d& normal) {
  centroid.setZero();
  for (const auto& p : pts) centroid += p;
  centroid /= static_cast<double>(pts.size());
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector2d d = p - centroid;
    S += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
  normal = es.eigenvectors().col(0).normalized();
}

void fill_stats(RefinedLine& L, const std::vector<Eigen::Vector2d>& pts) {
  double ss = 0, tt = 0;
  L.t_min = 1e300;
  L.t_max = -1e300;
  for (const auto& p : pts) {
    const double r = L.normal.dot(p) - L.offset_px;
    const double t = L.direction.dot(p - L.centroid);
    ss += r * r;
    tt += t * t;
    L.t_min = std::min(L.t_min, t);
    L.t_max = std::max(L.t_max, t);
  }
  const double n = static_cast<double>(pts.size());
  L.inliers = static_cast<int>(pts.size());
  L.rms_px = std::sqrt(ss / n);
  // Floor the residual at the quantisation of an edge locator (0.05 px) so σ is never zero.
  const double rms = std::max(L.rms_px, 0.05);
  L.sigma_offset_px = rms / std::sqrt(n);
  L.sigma_angle_rad = tt > 0 ? rms / std::sqrt(tt) : 1.0;
}

void orient(RefinedLine& L, const Eigen::Vector2d& reference_normal) {
  if (L.normal.dot(reference_normal) < 0) L.normal = -L.normal;
  L.direction = {-L.normal.y(), L.normal.x()};
  L.offset_px = L.normal.dot(L.centroid);
}

}  // namespace

RefinedLine fit_line_tls(const std::vector<Eigen::Vector2d>& points) {
  SG_EXPECTS(points.size() >= 2);
  RefinedLine L;
  tls(points, L.centroid, L.normal);
  orient(L, L.normal);
  fill_stats(L, points);
  L.inlier_indices.resize(points.size());
  std::iota(L.inlier_indices.begin(), L.inlier_indices.end(), 0);
  return L;
}

std::optional<RefinedLine> refine_line(const std::vector<Eigen::Vector2d>& points,
                                       const HoughLine& line, const RefineOptions& options,
                                       const std::vector<Eigen::Vector2d>* gradient_dirs) {
  SG_EXPECTS(!gradient_dirs || gradient_dirs->size() == points.size());
  Eigen::Vector2d n = line.normal();
  double c = line.rho_px;
  double band = options.initial_band_px;
  std::vector<int> idx;
  RefinedLine L;
  std::vector<std::pair<double, int>> keyed;  // (position along the line, point index)
  const int n_points = static_cast<int>(points.size());
  std::vector<double> dist(points.size());
  for (int it = 0; it <= options.iterations; ++it) {
    idx.clear();
    {
      // Distances to the line in a vectorisable loop (the same products and sums as
      // n.dot(p) − c, so the same points pass the band test).
      const double nx = n.x(), ny = n.y();
      static_assert(sizeof(Eigen::Vector2d) == 2 * sizeof(double));
      const double* p = reinterpret_cast<const double*>(points.data());
      for (int k = 0; k < n_points; ++k)
        dist[static_cast<std::size_t>(k)] = std::abs(nx * p[2 * k] + ny * p[2 * k + 1] - c);
    }
    for (int k = 0; k < n_points; ++k) {
      if (dist[static_cast<std::size_t>(k)] > band) continue;
      if (gradient_dirs && std::abs((*gradient_dirs)[k].dot(n)) < options.min_gradient_alignment)
        continue;
      idx.push_back(k);
    }
    if (static_cast<int>(idx.size()) < options.min_inliers) return std::nullopt;
    // Longest contiguous run along the line (a collinear edge elsewhere is another segment).
    // Sorted on precomputed positions: the same comparisons as on dir.dot(point), so the same
    // order.
    const Eigen::Vector2d dir(-n.y(), n.x());
    keyed.clear();
    for (int k : idx) keyed.emplace_back(dir.dot(points[k]), k);
    std::sort(keyed.begin(), keyed.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t k = 0; k < keyed.size(); ++k) idx[k] = keyed[k].second;
    std::size_t best_start = 0, best_len = 0, start = 0;
    for (std::size_t k = 1; k <= idx.size(); ++k) {
      if (k == idx.size() || keyed[k].first - keyed[k - 1].first > options.max_gap_px) {
        if (k - start > best_len) {
          best_len = k - start;
          best_start = start;
        }
        start = k;
      }
    }
    idx = std::vector<int>(idx.begin() + static_cast<long>(best_start),
                           idx.begin() + static_cast<long>(best_start + best_len));
    if (static_cast<int>(idx.size()) < options.min_inliers) return std::nullopt;
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(idx.size());
    for (int k : idx) pts.push_back(points[k]);
    tls(pts, L.centroid, L.normal);
    orient(L, n);
    n = L.normal;
    c = L.offset_px;
    band = options.final_band_px;
    if (it == options.iterations) {
      fill_stats(L, pts);
      L.inlier_indices = idx;
    }
  }
  return L;
}

std::vector<std::vector<int>> group_line_families(const std::vector<HoughLine>& lines,
                                                  double angle_tol_rad) {
  std::vector<int> order(lines.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return lines[a].score > lines[b].score; });
  std::vector<std::vector<int>> families;
  std::vector<double> seed_theta;
  for (int k : order) {
    bool placed = false;
    for (std::size_t f = 0; f < families.size(); ++f)
      if (line_angle_difference_rad(lines[k].theta_rad, seed_theta[f]) <= angle_tol_rad) {
        families[f].push_back(k);
        placed = true;
        break;
      }
    if (!placed) {
      families.push_back({k});
      seed_theta.push_back(lines[k].theta_rad);
    }
  }
  std::stable_sort(families.begin(), families.end(), [&](const auto& a, const auto& b) {
    if (a.size() != b.size()) return a.size() > b.size();
    int va = 0, vb = 0;
    for (int k : a) va += lines[k].votes;
    for (int k : b) vb += lines[k].votes;
    return va > vb;
  });
  return families;
}

}  // namespace stereoguide::features
