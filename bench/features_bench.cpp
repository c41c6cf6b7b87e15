// Hough transform + enhanced peak detector (METHODS A4) vs cv::HoughLines on the same edge map,
// same resolution (1 px, 0.5°) and vote threshold. Two variants of ours:
//  - standard: every edge pixel votes for every θ (what cv::HoughLines does), enhanced peaks;
//  - gradient: each sub-pixel edge point votes within ±15° of its gradient (what the stairs
//    pipeline uses), enhanced peaks.
// Counters: ours_ms, opencv_ms and opencv_over_ours (> 1 means ours is faster), line counts.
// Times are thread CPU times (see stairs_bench.cpp), one thread.
#include <benchmark/benchmark.h>

#include <ctime>
#include <opencv2/imgproc.hpp>

#include "stereoguide/features/edges.hpp"
#include "stereoguide/features/hough.hpp"

namespace {

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// A 640×480 edge map of a stair-like drawing: five near-parallel edges, two sides, noise.
cv::Mat test_image() {
  cv::Mat img(480, 640, CV_8U, cv::Scalar(90));
  cv::RNG rng(4);
  cv::Mat noise(img.size(), CV_8U);
  rng.fill(noise, cv::RNG::NORMAL, 0, 6);
  std::vector<cv::Point> poly{{180, 330}, {470, 300}, {455, 120}, {200, 140}};
  cv::fillConvexPoly(img, poly, cv::Scalar(170), cv::LINE_AA);
  for (int k = 1; k < 5; ++k)
    cv::line(img, {185 + 2 * k, 330 - 40 * k + k}, {468 - 2 * k, 300 - 38 * k}, cv::Scalar(130), 3,
             cv::LINE_AA);
  img += noise;
  return img;
}

void run(benchmark::State& state, bool gradient_voting) {
  cv::setNumThreads(1);
  cv::Mat edges;
  const auto edge_pts = stereoguide::features::canny_subpixel_edge_points(
      test_image(), cv::Rect(0, 0, 640, 480), {}, &edges);
  std::vector<Eigen::Vector2d> pts, grads;
  if (gradient_voting) {
    for (const auto& e : edge_pts) {
      pts.push_back(e.q_px);
      grads.push_back(e.gradient_dir);
    }
  } else {
    for (int v = 0; v < edges.rows; ++v)
      for (int u = 0; u < edges.cols; ++u)
        if (edges.at<unsigned char>(v, u)) pts.emplace_back(u, v);
  }
  stereoguide::features::HoughOptions o;
  o.rho_resolution_px = 1.0;
  o.theta_resolution_rad = CV_PI / 360;
  o.min_votes = 40;
  double ours = 0, theirs = 0;
  std::size_t n_ours = 0, n_cv = 0;
  for (auto _ : state) {
    const double t0 = thread_cpu_ms();
    stereoguide::features::HoughAccumulator acc(800, o);
    if (gradient_voting)
      acc.vote(pts, grads, 15.0 * CV_PI / 180);
    else
      acc.vote(pts);
    const auto lines = acc.peaks_enhanced();
    const double t1 = thread_cpu_ms();
    std::vector<cv::Vec2f> cv_lines;
    cv::HoughLines(edges, cv_lines, 1.0, CV_PI / 360, 40);
    const double t2 = thread_cpu_ms();
    benchmark::DoNotOptimize(lines.data());
    benchmark::DoNotOptimize(cv_lines.data());
    ours += t1 - t0;
    theirs += t2 - t1;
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

void BM_HoughEnhancedVsOpenCV(benchmark::State& state) { run(state, false); }
void BM_HoughEnhancedGradientVsOpenCV(benchmark::State& state) { run(state, true); }
BENCHMARK(BM_HoughEnhancedVsOpenCV)->Unit(benchmark::kMillisecond)->Iterations(20);
BENCHMARK(BM_HoughEnhancedGradientVsOpenCV)->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace
