// One stereo ball-tracking step (CamShift window, sub-pixel edges in both images, epipolar-band
// search, sphere fit, Kalman update) on a 640×480 rendered frame, against the OpenCV baseline of
// issue 5: full-frame cv::cvtColor + cv::inRange + cv::findContours on both images per frame.
// Counters: step_ms, baseline_ms and ratio = step / baseline (< 1: the tracker is faster), all
// from the thread's CPU time (CLOCK_THREAD_CPUTIME_ID: the machine is shared, wall time is not
// one core's latency).
#include <benchmark/benchmark.h>

#include <ctime>
#include <opencv2/imgproc.hpp>

#include "stereoguide/ball/stereo_ball_tracker.hpp"
#include "stereoguide/geometry/poses.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/renderer.hpp"

namespace {

using namespace stereoguide;

struct Frame {
  StereoRig rig;
  sim::StereoImages images;
};

// The ball 0.8 m (r ≈ 37 px: the `sim grasp` loop's range, the largest silhouette), 1, 2 (r ≈ 15
// px: the accuracy target's range) or 3 m ahead.
Frame make_frame(double distance_m) {
  {
    Frame fr;
    fr.rig = sim::humanoid_head_rig();
    Eigen::Isometry3d T_left_right = fr.rig.T_left_right();
    T_left_right.translation() = Eigen::Vector3d(0.10, 0, 0);
    fr.rig.T_right_left = T_left_right.inverse();
    const Eigen::Isometry3d T =
        T_world_camera_from_angles(Eigen::Vector3d(0, 0.05, 1.0), 0.0, 5.0 * 3.14159265 / 180);
    sim::Scene scene;
    scene.wall = sim::Wall{};
    sim::Sphere ball;
    ball.radius_m = 0.05;
    ball.center_world = T * Eigen::Vector3d(0.1 * distance_m, 0.025 * distance_m, distance_m);
    scene.spheres.push_back(ball);
    sim::RenderOptions o;
    o.supersample = 2;
    o.noise_sigma = 2.0;
    o.blur_sigma_px = 0.5;
    fr.images = sim::render_stereo(scene, fr.rig, T, o);
    return fr;
  }
}

const Frame& frame(int distance_mm = 2000) {
  static const Frame at_08m = make_frame(0.8), at_1m = make_frame(1.0), at_2m = make_frame(2.0),
                     at_3m = make_frame(3.0);
  switch (distance_mm) {
    case 800:
      return at_08m;
    case 1000:
      return at_1m;
    case 3000:
      return at_3m;
    default:
      return at_2m;
  }
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double baseline_once(const cv::Mat& left, const cv::Mat& right) {
  double area = 0;
  for (const cv::Mat* img : {&left, &right}) {
    cv::Mat hsv, a, b, mask;
    cv::cvtColor(*img, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(170, 115, 30), cv::Scalar(180, 255, 255), a);
    cv::inRange(hsv, cv::Scalar(0, 115, 30), cv::Scalar(10, 255, 255), b);
    cv::bitwise_or(a, b, mask);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    for (const auto& c : contours) area += cv::contourArea(c);
  }
  return area;
}

// Args: ball distance (mm: 800, 1000, 2000 or 3000), silhouette ray cap (EdgeOptions::max_rays;
// 0: the default).
void BM_BallTrackingStep(benchmark::State& state) {
  const Frame& f = frame(static_cast<int>(state.range(0)));
  ball::BallTrackerOptions options;
  if (state.range(1) > 0) options.edges.max_rays = static_cast<int>(state.range(1));
  ball::StereoBallTracker tracker(f.rig, options);
  double t = 0;
  if (!tracker.process(f.images.left, f.images.right, t).found()) {
    state.SkipWithError("ball not found in the benchmark frame");
    return;
  }
  // The baseline, timed in the same run.
  constexpr int kBaselineRuns = 50;
  const double b0 = thread_cpu_ms();
  double sink = 0;
  for (int i = 0; i < kBaselineRuns; ++i) sink += baseline_once(f.images.left, f.images.right);
  benchmark::DoNotOptimize(sink);
  const double baseline_ms = (thread_cpu_ms() - b0) / kBaselineRuns;
  int lost = 0;
  const double s0 = thread_cpu_ms();
  std::int64_t steps = 0;
  for (auto _ : state) {
    t += 1.0 / 30;
    const auto r = tracker.process(f.images.left, f.images.right, t);
    lost += r.found() ? 0 : 1;
    benchmark::DoNotOptimize(r);
    ++steps;
  }
  const double step_ms =
      (thread_cpu_ms() - s0) / static_cast<double>(std::max<std::int64_t>(steps, 1));
  state.counters["step_ms"] = step_ms;
  state.counters["baseline_ms"] = baseline_ms;
  state.counters["ratio"] = step_ms / baseline_ms;
  state.counters["lost"] = lost;
}
BENCHMARK(BM_BallTrackingStep)
    ->ArgNames({"distance_mm", "max_rays"})
    ->Args({800, 0})
    ->Args({1000, 0})
    ->Args({2000, 0})
    ->Args({3000, 0})
    ->Unit(benchmark::kMicrosecond);

void BM_BallBaselineInRangeContours(benchmark::State& state) {
  const Frame& f = frame();
  for (auto _ : state) benchmark::DoNotOptimize(baseline_once(f.images.left, f.images.right));
}
BENCHMARK(BM_BallBaselineInRangeContours)->Unit(benchmark::kMicrosecond);

}  // namespace
