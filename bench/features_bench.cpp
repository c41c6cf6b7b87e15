// Hough transform + enhanced peak detector (METHODS A4) vs cv::HoughLines on the same edge map.
// Counters: ours_ms, opencv_ms and opencv_over_ours (> 1 means ours is faster).
#include <chrono>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "stereoguide/features/edges.hpp"
#include "stereoguide/features/hough.hpp"

namespace {

// A 640×480 edge map of a stair-like drawing: five near-parallel edges, two sides, noise.
cv::Mat test_edges() {
  cv::Mat img(480, 640, CV_8U, cv::Scalar(90));
  cv::RNG rng(4);
  cv::Mat noise(img.size(), CV_8U);
  rng.fill(noise, cv::RNG::NORMAL, 0, 6);
  std::vector<cv::Point> poly{{180, 330}, {470, 300}, {455, 120}, {200, 140}};
  cv::fillConvexPoly(img, poly, cv::Scalar(170), cv::LINE_AA);
  for (int k = 1; k < 5; ++k)
    cv::line(img, {185 + 2 * k, 330 - 40 * k + k}, {468 - 2 * k, 300 - 38 * k}, cv::Scalar(130), 3, cv::LINE_AA);
  img += noise;
  return stereoguide::features::canny_edges_in_region(img, cv::Rect(0, 0, 640, 480));
}

void BM_HoughEnhancedVsOpenCV(benchmark::State& state) {
  const cv::Mat edges = test_edges();
  std::vector<Eigen::Vector2d> pts;
  for (int v = 0; v < edges.rows; ++v)
    for (int u = 0; u < edges.cols; ++u)
      if (edges.at<unsigned char>(v, u)) pts.emplace_back(u, v);
  stereoguide::features::HoughOptions o;
  o.rho_resolution_px = 1.0;
  o.theta_resolution_rad = CV_PI / 360;
  o.min_votes = 40;
  double ours = 0, theirs = 0;
  std::size_t n_ours = 0, n_cv = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    stereoguide::features::HoughAccumulator acc(800, o);
    acc.vote(pts);
    const auto lines = acc.peaks_enhanced();
    auto t1 = std::chrono::steady_clock::now();
    std::vector<cv::Vec2f> cv_lines;
    cv::HoughLines(edges, cv_lines, 1.0, CV_PI / 360, 40);
    auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(lines.data());
    benchmark::DoNotOptimize(cv_lines.data());
    ours += std::chrono::duration<double, std::milli>(t1 - t0).count();
    theirs += std::chrono::duration<double, std::milli>(t2 - t1).count();
    n_ours = lines.size();
    n_cv = cv_lines.size();
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["ours_ms"] = ours / it;
  state.counters["opencv_ms"] = theirs / it;
  state.counters["opencv_over_ours"] = theirs / ours;
  state.counters["lines_ours"] = static_cast<double>(n_ours);
  state.counters["lines_opencv"] = static_cast<double>(n_cv);
  state.counters["edge_points"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_HoughEnhancedVsOpenCV)->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace
