#include "stereoguide/features/hough.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "stereoguide/features/line_fit.hpp"

namespace sgf = stereoguide::features;

namespace {

// Points of the segment u cos θ + v sin θ = ρ inside a w × h image, one per pixel of length.
std::vector<Eigen::Vector2d> line_points(double rho, double theta, int w, int h, double noise = 0,
                                         unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, noise > 0 ? noise : 1);
  const Eigen::Vector2d nrm(std::cos(theta), std::sin(theta)), dir(-nrm.y(), nrm.x());
  const Eigen::Vector2d p0 = rho * nrm;
  std::vector<Eigen::Vector2d> pts;
  for (double t = -2000; t <= 2000; t += 1.0) {
    Eigen::Vector2d q = p0 + t * dir;
    if (q.x() < 0 || q.y() < 0 || q.x() > w - 1 || q.y() > h - 1) continue;
    if (noise > 0) q += n(rng) * nrm;
    pts.push_back(q);
  }
  return pts;
}

int count_near(const std::vector<sgf::HoughLine>& lines, double rho, double theta, double rho_tol,
               double th_tol) {
  sgf::HoughLine ref;
  ref.rho_px = rho;
  ref.theta_rad = theta;
  int k = 0;
  for (const auto& l : lines)
    if (sgf::same_line(l, ref, th_tol, rho_tol)) ++k;
  return k;
}

}  // namespace

TEST(Hough, FindsSingleLineWithBothDetectors) {
  sgf::HoughAccumulator acc(800);
  const double rho = 153.3, theta = 1.2;
  acc.vote(line_points(rho, theta, 640, 480));
  for (const auto& peaks : {acc.peaks_enhanced(), acc.peaks_nms()}) {
    ASSERT_GE(peaks.size(), 1u);
    EXPECT_NEAR(peaks[0].rho_px, rho, 1.0);
    EXPECT_NEAR(peaks[0].theta_rad, theta, 0.01);
    EXPECT_EQ(count_near(peaks, rho, theta, 10, 0.05), 1);
  }
}

TEST(Hough, WrapAroundNearVerticalLineAppearsOnce) {
  // θ just below π: the same line also votes at θ ≈ 0 with ρ mirrored.
  for (double theta : {std::numbers::pi - 0.002, std::numbers::pi - 0.0045, 0.001, 0.004}) {
    sgf::HoughAccumulator acc(800);
    const double u0 = 300;
    const double rho = u0 * std::cos(theta) + 240 * std::sin(theta);
    acc.vote(line_points(rho, theta, 640, 480));
    for (const auto& peaks : {acc.peaks_enhanced(), acc.peaks_nms()}) {
      ASSERT_GE(peaks.size(), 1u) << theta;
      EXPECT_EQ(count_near(peaks, rho, theta, 6, 0.03), 1) << "theta " << theta;
      EXPECT_GE(peaks[0].theta_rad, 0.0);
      EXPECT_LT(peaks[0].theta_rad, std::numbers::pi);
    }
  }
}

TEST(Hough, WrappedAccessMirrorsRho) {
  sgf::HoughAccumulator acc(100);
  acc.vote(line_points(-40, std::numbers::pi - 0.001, 200, 200));
  const int n = acc.theta_bins();
  for (int i = 0; i < acc.rho_bins(); ++i) {
    EXPECT_EQ(acc.wrapped(i, n), acc.votes_at(acc.rho_bins() - 1 - i, 0));
    EXPECT_EQ(acc.wrapped(i, -1), acc.votes_at(acc.rho_bins() - 1 - i, n - 1));
  }
}

TEST(Hough, EnhancedResponseFormula) {
  sgf::HoughAccumulator acc(50);
  acc.vote(line_points(10, 0.7, 60, 60));
  const cv::Mat r = acc.enhanced_response();
  const double c45 = std::sqrt(0.5);
  for (int i = 1; i + 1 < acc.rho_bins(); i += 7)
    for (int j = 1; j + 1 < acc.theta_bins(); j += 5) {
      const int z5 = acc.votes_at(i, j);
      if (z5 == 0) continue;
      double s = 0;
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj)
          if (di || dj) s += ((di && dj) ? c45 : 1.0) * (z5 - acc.votes_at(i + di, j + dj));
      EXPECT_NEAR(r.at<double>(i, j), std::max(0.0, s), 1e-9);
    }
}

TEST(Hough, EnhancedSeparatesCloseParallelLinesAtLeastAsWellAsNms) {
  // Two parallel 300-px segments d px apart: smallest d at which each detector reports both.
  auto min_sep = [](bool enhanced) {
    for (double d = 1.0; d <= 12.0; d += 0.5) {
      sgf::HoughOptions o;
      o.suppression_cells = 1;
      sgf::HoughAccumulator acc(800, o);
      const double theta = 1.45, rho = 200;
      auto a = line_points(rho, theta, 640, 480, 0.3, 1);
      auto b = line_points(rho + d, theta, 640, 480, 0.3, 2);
      a.insert(a.end(), b.begin(), b.end());
      acc.vote(a);
      const auto peaks = enhanced ? acc.peaks_enhanced() : acc.peaks_nms();
      const bool both = count_near(peaks, rho, theta, 0.75, 0.01) >= 1 &&
                        count_near(peaks, rho + d, theta, 0.75, 0.01) >= 1;
      if (both) return d;
    }
    return 99.0;
  };
  const double d_enh = min_sep(true), d_nms = min_sep(false);
  RecordProperty("min_separation_enhanced_px", std::to_string(d_enh));
  RecordProperty("min_separation_nms_px", std::to_string(d_nms));
  std::printf("min separation: enhanced %.1f px, nms %.1f px\n", d_enh, d_nms);
  EXPECT_LE(d_enh, d_nms);
  EXPECT_LE(d_enh, 4.0);
}

TEST(LineFit, RefineRecoversSubpixelLine) {
  const double rho = 120.37, theta = 0.3;
  auto pts = line_points(rho, theta, 640, 480, 0.3, 7);
  sgf::HoughLine seed;
  seed.rho_px = std::round(rho);
  seed.theta_rad = theta + 0.008;
  const auto L = sgf::refine_line(pts, seed);
  ASSERT_TRUE(L);
  const Eigen::Vector2d n(std::cos(theta), std::sin(theta));
  EXPECT_NEAR(std::abs(L->normal.dot(n)), 1.0, 1e-5);
  EXPECT_NEAR(L->distance_px(rho * n), 0.0, 0.05);
  EXPECT_NEAR(L->rms_px, 0.3, 0.05);
  EXPECT_GT(L->inliers, 400);
  // σ of the offset is consistent with the residual.
  EXPECT_NEAR(L->sigma_offset_px, L->rms_px / std::sqrt(L->inliers), 1e-12);
}

TEST(LineFit, RefineKeepsLongestRun) {
  auto pts = line_points(100, 1.5708, 640, 480);  // horizontal v = 100
  std::vector<Eigen::Vector2d> cut;
  for (const auto& p : pts)
    if (p.x() < 200 || p.x() > 260) cut.push_back(p);  // gap of 60 px: runs of 200 and 379 px
  sgf::HoughLine seed;
  seed.rho_px = 100;
  seed.theta_rad = 1.5708;
  const auto L = sgf::refine_line(cut, seed);
  ASSERT_TRUE(L);
  EXPECT_NEAR(std::min(L->start().x(), L->end().x()), 261, 1.5);
  EXPECT_NEAR(std::max(L->start().x(), L->end().x()), 639, 1.5);
}

TEST(LineFit, FamiliesGroupParallelLinesAcrossTheSeam) {
  std::vector<sgf::HoughLine> lines(5);
  lines[0] = {100, 0.01, 50, 50};
  lines[1] = {-150, std::numbers::pi - 0.01, 40, 40};  // parallel to [0] across the seam
  lines[2] = {200, 1.5, 60, 60};
  lines[3] = {230, 1.52, 30, 30};
  lines[4] = {260, 1.49, 20, 20};
  const auto fam = sgf::group_line_families(lines, 0.05);
  ASSERT_EQ(fam.size(), 2u);
  EXPECT_EQ(fam[0].size(), 3u);
  EXPECT_EQ(fam[1].size(), 2u);
}

TEST(Hough, GradientWindowVotingFindsTheSamePeaks) {
  // Three lines (one near the θ seam); each point's gradient is its line's normal, with 3° noise.
  const std::vector<std::pair<double, double>> truth{
      {120, 0.3}, {-80, 1.9}, {60, std::numbers::pi - 0.004}};
  std::vector<Eigen::Vector2d> pts, grads;
  std::mt19937 rng(5);
  std::normal_distribution<double> ang(0, 3.0 * std::numbers::pi / 180);
  for (const auto& [rho, theta] : truth) {
    // Centred coordinates: points of the line within |q| ≤ 200.
    const Eigen::Vector2d nrm(std::cos(theta), std::sin(theta)), dir(-nrm.y(), nrm.x());
    for (double t = -150; t <= 150; t += 1.0) {
      pts.push_back(rho * nrm + t * dir);
      const double a =
          theta + ang(rng) + (t > 0 ? std::numbers::pi : 0.0);  // either sign of the gradient
      grads.emplace_back(std::cos(a), std::sin(a));
    }
  }
  sgf::HoughOptions o;
  o.min_votes = 40;
  sgf::HoughAccumulator full(300, o), windowed(300, o);
  full.vote(pts);
  windowed.vote(pts, grads, 15.0 * std::numbers::pi / 180);
  const auto a = full.peaks_enhanced(), b = windowed.peaks_enhanced();
  for (const auto& [rho, theta] : truth) {
    EXPECT_EQ(count_near(a, rho, theta, 1.5, 0.02), 1) << rho;
    EXPECT_EQ(count_near(b, rho, theta, 1.5, 0.02), 1) << rho;
  }
  // At the true cells both accumulators hold the same votes (all of the line's points vote there).
  EXPECT_EQ(a.size(), b.size());
  // Windowed voting touches about 61 of 360 θ cells per point.
  EXPECT_LT(cv::sum(windowed.votes())[0], 0.2 * cv::sum(full.votes())[0]);
}
