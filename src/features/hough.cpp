#include "stereoguide/features/hough.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::features {

Eigen::Vector2d HoughLine::normal() const { return {std::cos(theta_rad), std::sin(theta_rad)}; }

HoughAccumulator::HoughAccumulator(double rho_max_px, const HoughOptions& options)
    : options_(options) {
  SG_EXPECTS(rho_max_px > 0 && options.rho_resolution_px > 0 && options.theta_resolution_rad > 0);
  const int n_theta =
      std::max(4, static_cast<int>(std::lround(kPi / options.theta_resolution_rad)));
  theta_step_ = kPi / n_theta;
  const int half = static_cast<int>(std::ceil(rho_max_px / options.rho_resolution_px)) + 1;
  votes_ = cv::Mat::zeros(2 * half + 1, n_theta, CV_32S);  // odd row count: symmetric ρ grid
  // The cos/sin tables depend on N_θ only; a detector builds one accumulator per frame with the
  // same N_θ, so the last tables are kept (per thread) instead of 2 N_θ libm calls per frame.
  thread_local std::vector<double> last_cos, last_sin;
  if (static_cast<int>(last_cos.size()) != n_theta) {
    last_cos.resize(n_theta);
    last_sin.resize(n_theta);
    for (int j = 0; j < n_theta; ++j) {
      last_cos[j] = std::cos(theta_of(j));
      last_sin[j] = std::sin(theta_of(j));
    }
  }
  cos_ = last_cos;
  sin_ = last_sin;
}

void HoughAccumulator::vote(const std::vector<Eigen::Vector2d>& points) {
  // Row index lround(ρ/Δρ + c); for arguments ≥ −0.5 (the only ones inside the grid) that is
  // ⌊ρ/Δρ + c + 0.5⌋, i.e. a truncation of a non-negative number.
  const double c = 0.5 * (votes_.rows - 1) + 0.5;
  const double inv = 1.0 / options_.rho_resolution_px;
  const int n_theta = votes_.cols, n_rho = votes_.rows;
  std::vector<double> cs(cos_.size()), sn(sin_.size());
  for (std::size_t j = 0; j < cs.size(); ++j) {
    cs[j] = cos_[j] * inv;
    sn[j] = sin_[j] * inv;
  }
  int* data = votes_.ptr<int>(0);
  points_.insert(points_.end(), points.begin(), points.end());
  for (const auto& q : points) {
    for (int j = 0; j < n_theta; ++j) {
      const double x = q.x() * cs[j] + q.y() * sn[j] + c;
      if (x >= 0 && x < n_rho) ++data[static_cast<int>(x) * n_theta + j];
    }
  }
}

void HoughAccumulator::vote(const std::vector<Eigen::Vector2d>& points,
                            const std::vector<Eigen::Vector2d>& gradient_dirs, double window_rad) {
  SG_EXPECTS(points.size() == gradient_dirs.size() && window_rad > 0);
  const int n_theta = votes_.cols, n_rho = votes_.rows;
  const int w = static_cast<int>(std::ceil(window_rad / theta_step_));
  if (2 * w + 1 >= n_theta) {
    vote(points);
    return;
  }
  const double c = 0.5 * (n_rho - 1) + 0.5;  // see vote(points)
  const double inv = 1.0 / options_.rho_resolution_px;
  std::vector<double> cs(cos_.size()), sn(sin_.size());
  for (std::size_t j = 0; j < cs.size(); ++j) {
    cs[j] = cos_[j] * inv;
    sn[j] = sin_[j] * inv;
  }
  int* data = votes_.ptr<int>(0);
  points_.insert(points_.end(), points.begin(), points.end());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& q = points[k];
    double phi = std::atan2(gradient_dirs[k].y(), gradient_dirs[k].x());  // (−π, π]
    if (phi < 0) phi += kPi;  // the normal's θ, [0, π]
    const int j0 = static_cast<int>(std::lround(phi / theta_step_));
    // Columns j0 − w … j0 + w folded into [0, N_θ) (θ ± π is the same line, ρ from cos/sin of
    // θ_j), as up to three contiguous ranges so the inner loop has no wrap test.
    auto run = [&](int ja, int jb) {
      for (int j = ja; j <= jb; ++j) {
        const double x = q.x() * cs[j] + q.y() * sn[j] + c;
        if (x >= 0 && x < n_rho) ++data[static_cast<int>(x) * n_theta + j];
      }
    };
    int lo = j0 - w, hi = j0 + w;
    if (lo < 0) {
      run(lo + n_theta, n_theta - 1);
      lo = 0;
    }
    if (hi >= n_theta) {
      run(0, hi - n_theta);
      hi = n_theta - 1;
    }
    run(lo, hi);
  }
}

void HoughAccumulator::vote_edge_map(const cv::Mat& edges) {
  SG_EXPECTS(edges.type() == CV_8UC1);
  std::vector<Eigen::Vector2d> pts;
  for (int v = 0; v < edges.rows; ++v) {
    const unsigned char* row = edges.ptr<unsigned char>(v);
    for (int u = 0; u < edges.cols; ++u)
      if (row[u]) pts.emplace_back(u, v);
  }
  vote(pts);
}

namespace {
// Folds a (ρ row, θ column) cell across the θ seam: column j + N_θ (or j − N_θ) is the same θ
// shifted by π, i.e. ρ mirrored. nullopt when the folded row lies outside the accumulator.
std::optional<cv::Point> fold_cell(int i, int j, const cv::Size& size) {
  while (j < 0) {
    j += size.width;
    i = size.height - 1 - i;
  }
  while (j >= size.width) {
    j -= size.width;
    i = size.height - 1 - i;
  }
  if (i < 0 || i >= size.height) return std::nullopt;
  return cv::Point(j, i);
}
}  // namespace

int HoughAccumulator::wrapped(int i, int j) const {
  const auto cell = fold_cell(i, j, votes_.size());
  return cell ? votes_.at<int>(*cell) : 0;
}

cv::Mat HoughAccumulator::enhanced_response() const { return enhanced_response(nullptr); }

double HoughAccumulator::response_at(int i, int j) const {
  static const double kDiag = std::numbers::sqrt2 / 2;  // cos 45°
  const int n_theta = votes_.cols;
  const int* row = votes_.ptr<int>(i);
  const int z5 = row[j];
  if (z5 == 0) return 0;
  const bool interior = i > 0 && i + 1 < votes_.rows && j > 0 && j + 1 < n_theta;
  double s = 0;
  if (interior) {
    const int* up = votes_.ptr<int>(i - 1);
    const int* dn = votes_.ptr<int>(i + 1);
    s = (z5 - up[j]) + (z5 - dn[j]) + (z5 - row[j - 1]) + (z5 - row[j + 1]) +
        kDiag * ((z5 - up[j - 1]) + (z5 - up[j + 1]) + (z5 - dn[j - 1]) + (z5 - dn[j + 1]));
  } else {
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        if (di == 0 && dj == 0) continue;
        const double cm = (di != 0 && dj != 0) ? kDiag : 1.0;
        s += cm * (z5 - wrapped(i + di, j + dj));
      }
  }
  return std::max(0.0, s);
}

cv::Mat HoughAccumulator::enhanced_response(double* max_response) const {
  cv::Mat r(votes_.size(), CV_64F);  // every cell written below (one pass, no separate zeroing)
  double max_r = 0;                  // the responses are ≥ 0
  for (int i = 0; i < votes_.rows; ++i) {
    double* out = r.ptr<double>(i);
    for (int j = 0; j < votes_.cols; ++j) {
      out[j] = response_at(i, j);
      max_r = std::max(max_r, out[j]);
    }
  }
  if (max_response) *max_response = max_r;
  return r;
}

std::vector<int> HoughAccumulator::cells_with_min_votes() const {
  std::vector<int> cells;
  for (int i = 0; i < votes_.rows; ++i) {
    const int* row = votes_.ptr<int>(i);
    for (int j = 0; j < votes_.cols; ++j)
      if (row[j] >= options_.min_votes) cells.push_back(i * votes_.cols + j);
  }
  return cells;
}

template <class Score>
std::vector<HoughLine> HoughAccumulator::select_peaks(const Score& score, double min_score,
                                                      const std::vector<int>& candidates) const {
  const int k = std::max(1, options_.suppression_cells);
  const int n_theta = votes_.cols;
  auto score_at = [&](int i, int j) {
    const auto cell = fold_cell(i, j, votes_.size());
    return cell ? score(cell->y, cell->x) : -1.0;
  };
  std::vector<HoughLine> peaks;
  for (const int cell : candidates) {  // raster order, votes ≥ min_votes
    const int i = cell / n_theta, j = cell % n_theta;
    const double s = score(i, j);
    if (s < min_score || s <= 0) continue;
    bool is_max = true;
    // Strict maximum against cells earlier in scan order, ≥ against later ones, so a plateau
    // yields exactly one peak; across the θ seam the folded cells take part the same way.
    if (i >= k && i + k < votes_.rows && j >= k && j + k < n_theta) {  // interior: no folding
      for (int di = -k; di <= k && is_max; ++di) {
        for (int dj = -k; dj <= k; ++dj) {
          if (di == 0 && dj == 0) continue;
          const double o = score(i + di, j + dj);
          if (o > s || ((di < 0 || (di == 0 && dj < 0)) && o == s)) {
            is_max = false;
            break;
          }
        }
      }
    } else {
      for (int di = -k; di <= k && is_max; ++di)
        for (int dj = -k; dj <= k; ++dj) {
          if (di == 0 && dj == 0) continue;
          const double o = score_at(i + di, j + dj);
          const int jj = j + dj;
          const bool before =
              (jj < 0 || jj >= n_theta) ? (jj < 0) : (di < 0 || (di == 0 && dj < 0));
          if (o > s || (before && o == s)) {
            is_max = false;
            break;
          }
        }
    }
    if (!is_max) continue;
    HoughLine line;
    line.rho_px = rho_of(i);
    line.theta_rad = theta_of(j);
    line.votes = votes_.at<int>(i, j);
    line.score = s;
    peaks.push_back(line);
  }
  std::sort(peaks.begin(), peaks.end(), [](const HoughLine& a, const HoughLine& b) {
    return a.score != b.score ? a.score > b.score : a.votes > b.votes;
  });
  // Final wrap-aware de-duplication (a plateau split by the seam is still one line).
  std::vector<HoughLine> kept;
  const double tol_theta = k * theta_step_ + 1e-9, tol_rho = k * options_.rho_resolution_px + 1e-9;
  std::vector<char> claimed(points_.size(), 0);
  std::vector<int> near;
  // The distances to the line of all points in a vectorisable loop on coordinate arrays (the
  // same products and sums as n.dot(p) − c, so the same points pass the band test).
  const std::size_t n_points = points_.size();
  std::vector<double> xs(n_points), ys(n_points);
  for (std::size_t m = 0; m < n_points; ++m) {
    xs[m] = points_[m].x();
    ys[m] = points_[m].y();
  }
  std::vector<double> dist(n_points);
  const std::size_t max_candidates = static_cast<std::size_t>(std::max(1, options_.max_lines)) * 8;
  for (std::size_t ci = 0; ci < peaks.size() && ci < max_candidates; ++ci) {
    const auto& p = peaks[ci];
    bool dup = false;
    for (const auto& q : kept)
      if (same_line(p, q, tol_theta, tol_rho)) {
        dup = true;
        break;
      }
    if (dup) continue;
    // Support of the candidate: points within claim_band of the cell's line, then of its
    // total-least-squares refit (twice), so a line whose true (ρ, θ) falls between cells claims
    // all its points, not only those of the cell it voted most into.
    Eigen::Vector2d n = p.normal();
    double c = p.rho_px;
    int unclaimed = 0;
    for (int pass = 0; pass < 3; ++pass) {
      near.clear();
      unclaimed = 0;
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      {
        const double nx = n.x(), ny = n.y();
        double* d = dist.data();
        const double* x = xs.data();
        const double* y = ys.data();
        for (std::size_t m = 0; m < n_points; ++m) d[m] = std::abs(nx * x[m] + ny * y[m] - c);
      }
      for (std::size_t m = 0; m < n_points; ++m)
        if (dist[m] <= options_.claim_band_px) {
          near.push_back(static_cast<int>(m));
          mean += points_[m];
          unclaimed += !claimed[m];
        }
      if (near.size() < 3 || pass == 2) break;
      // A candidate with few unclaimed points near its own cell's line is a side lobe or a
      // second copy of an accepted line; refits would only converge onto that line (saves the
      // refits for most rejected candidates).
      if (pass == 0 && unclaimed < options_.min_votes / 2) break;
      mean /= static_cast<double>(near.size());
      Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
      for (int m : near) S += (points_[m] - mean) * (points_[m] - mean).transpose();
      // Smallest-eigenvalue eigenvector of the 2×2 scatter matrix, in closed form.
      const double half_diff = 0.5 * (S(0, 0) - S(1, 1));
      const double ang = 0.5 * std::atan2(S(0, 1), half_diff);  // direction of largest spread
      const Eigen::Vector2d nn(-std::sin(ang), std::cos(ang));
      n = nn.dot(n) < 0 ? -nn : nn;
      c = n.dot(mean);
    }
    if (unclaimed < options_.min_votes ||
        unclaimed < options_.min_unclaimed_fraction * static_cast<double>(near.size()))
      continue;
    for (int m : near) claimed[m] = 1;
    kept.push_back(p);
    if (static_cast<int>(kept.size()) >= options_.max_lines) break;
  }
  return kept;
}

std::vector<HoughLine> HoughAccumulator::peaks_enhanced() const {
  // The response is evaluated only where it is needed (the candidate cells and their
  // suppression windows), cell by cell with the same arithmetic as enhanced_response(). Its
  // maximum: r = Σ c_m (z5 − z_m) ≤ z5 Σ c_m = (4 + 4 cos 45°) z5 ≈ 6.83 z5 (votes ≥ 0), so a
  // cell with 6.9 z5 ≤ the largest r found so far cannot hold the maximum. One pass lists the
  // cells with enough votes (the peak candidates) and finds the cell with the most votes, whose
  // r seeds the maximum; if the seed is ≥ 6.9 · min_votes only candidates can beat it, otherwise
  // every cell is tested against the bound.
  constexpr double kBound = 6.9;
  std::vector<int> candidates;
  const int min_votes = options_.min_votes;
  int best_votes = -1, best_cell = 0;
  for (int i = 0; i < votes_.rows; ++i) {
    const int* row = votes_.ptr<int>(i);
    // A row's largest count first (a vectorisable reduction): most rows hold no candidate and
    // no new maximum, and are passed over.
    int row_max = 0;
    for (int j = 0; j < votes_.cols; ++j) row_max = std::max(row_max, row[j]);
    if (row_max < min_votes && row_max <= best_votes) continue;
    for (int j = 0; j < votes_.cols; ++j) {
      const int z = row[j];
      if (z >= min_votes) candidates.push_back(i * votes_.cols + j);
      if (z > best_votes) {
        best_votes = z;
        best_cell = i * votes_.cols + j;
      }
    }
  }
  const int n_theta = votes_.cols;
  double max_r = response_at(best_cell / n_theta, best_cell % n_theta);
  if (max_r >= kBound * min_votes) {
    for (const int cell : candidates) {
      const int z = votes_.ptr<int>(0)[cell];
      if (kBound * z > max_r) max_r = std::max(max_r, response_at(cell / n_theta, cell % n_theta));
    }
  } else {
    for (int i = 0; i < votes_.rows; ++i) {
      const int* row = votes_.ptr<int>(i);
      for (int j = 0; j < n_theta; ++j)
        if (kBound * row[j] > max_r) max_r = std::max(max_r, response_at(i, j));
    }
  }
  return select_peaks([this](int i, int j) { return response_at(i, j); },
                      options_.min_response_ratio * max_r, candidates);
}

std::vector<HoughLine> HoughAccumulator::peaks_nms() const {
  return select_peaks([this](int i, int j) { return static_cast<double>(votes_.at<int>(i, j)); },
                      options_.min_votes, cells_with_min_votes());
}

double line_angle_difference_rad(double theta_a, double theta_b) {
  double d = std::fmod(std::abs(theta_a - theta_b), kPi);
  return std::min(d, kPi - d);
}

bool same_line(const HoughLine& a, const HoughLine& b, double angle_tol_rad, double rho_tol_px) {
  double dtheta = b.theta_rad - a.theta_rad;
  double rho_b = b.rho_px;
  // Fold b into a's half-turn: θ ± π with ρ mirrored.
  if (dtheta > kPi / 2) {
    dtheta -= kPi;
    rho_b = -rho_b;
  } else if (dtheta < -kPi / 2) {
    dtheta += kPi;
    rho_b = -rho_b;
  }
  return std::abs(dtheta) <= angle_tol_rad && std::abs(rho_b - a.rho_px) <= rho_tol_px;
}

}  // namespace stereoguide::features
