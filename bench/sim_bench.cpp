// Simulator renderer speed (issue 2 target: one 640×480 stereo pair at 2×2 supersampling in
// ≤ 150 ms on one core). Baseline in the same run: OpenCV warping a floor texture to the same two
// 640×480 images with cv::warpPerspective (bilinear) — the cheapest way to "render" a textured
// floor; the ratio says how much the exact ray caster costs over it.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/renderer.hpp"

namespace {

using namespace stereoguide;
using Clock = std::chrono::steady_clock;

// CPU time of the calling thread (ms): "one core" without the other processes of a shared machine
// (on a loaded machine the wall time also counts the time the thread waited for a core).
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

// Runs OpenCV's baseline for the same output: two 640×480 warps of a 1024×1024 BGR texture.
double opencv_warp_pair_ms(int repetitions) {
  cv::Mat texture(1024, 1024, CV_8UC3);
  cv::RNG rng(1);
  rng.fill(texture, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2.0);
  const cv::Mat H = (cv::Mat_<double>(3, 3) << 0.8, 0.1, 20, 0.02, 1.1, 30, 1e-4, 8e-4, 1);
  cv::Mat out;
  const auto t0 = Clock::now();
  for (int i = 0; i < repetitions; ++i) {
    for (int side = 0; side < 2; ++side) {
      cv::warpPerspective(texture, out, H, cv::Size(640, 480), cv::INTER_LINEAR);
      benchmark::DoNotOptimize(out.data);
    }
  }
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / repetitions;
}

// One core: OpenCV's own threads (blur, warp) off for the duration of the benchmark.
struct SingleThreadedOpenCv {
  int previous = cv::getNumThreads();
  SingleThreadedOpenCv() { cv::setNumThreads(1); }
  ~SingleThreadedOpenCv() { cv::setNumThreads(previous); }
};

void BM_SimRenderStereoPair640x480(benchmark::State& state) {
  SingleThreadedOpenCv one_core;
  const StereoRig rig = sim::humanoid_head_rig();
  const sim::Scene scene = sim::default_stair_scene();
  const Eigen::Isometry3d pose = sim::humanoid_head_pose();
  sim::RenderOptions options = sim::default_render_options(1);
  options.supersample = static_cast<int>(state.range(0));
  sim::render_stereo(scene, rig, pose, options);  // builds the cached ray tables (not timed)
  double total_ms = 0, total_cpu_ms = 0;
  std::int64_t pairs = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_ms();
    auto images = sim::render_stereo(scene, rig, pose, options);
    total_cpu_ms += thread_cpu_ms() - c0;
    total_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    ++pairs;
    benchmark::DoNotOptimize(images.left.data);
  }
  const double render_ms = total_ms / static_cast<double>(pairs);
  const double warp_ms = opencv_warp_pair_ms(20);
  state.counters["ms_per_pair"] = render_ms;
  state.counters["cpu_ms_per_pair"] = total_cpu_ms / static_cast<double>(pairs);
  state.counters["opencv_warp_ms_per_pair"] = warp_ms;
  state.counters["ratio_vs_opencv_warp"] = render_ms / warp_ms;
  state.counters["target_ms"] = 150;
}
BENCHMARK(BM_SimRenderStereoPair640x480)
    ->Arg(2)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// A 160×120 region of interest (closed-loop experiments render only around the target).
void BM_SimRenderRoi160x120(benchmark::State& state) {
  SingleThreadedOpenCv one_core;
  const StereoRig rig = sim::humanoid_head_rig();
  const sim::Scene scene = sim::default_stair_scene();
  const Eigen::Isometry3d pose = sim::humanoid_head_pose();
  sim::RenderOptions options = sim::default_render_options(1);
  options.roi = cv::Rect(240, 180, 160, 120);
  sim::render_stereo(scene, rig, pose, options);
  for (auto _ : state) {
    auto images = sim::render_stereo(scene, rig, pose, options);
    benchmark::DoNotOptimize(images.left.data);
  }
}
BENCHMARK(BM_SimRenderRoi160x120)->Unit(benchmark::kMillisecond);

// The first render from a new camera: builds its ray table (undistortion of every supersample,
// paid once per camera) and renders one view.
void BM_SimFirstRenderNewCamera640x480(benchmark::State& state) {
  SingleThreadedOpenCv one_core;
  const StereoRig rig = sim::humanoid_head_rig();
  const sim::Scene scene = sim::default_stair_scene();
  sim::RenderOptions options;
  options.supersample = 2;
  for (auto _ : state) {
    sim::clear_ray_table_cache();
    auto image = sim::render_view(scene, rig.left, sim::humanoid_head_pose(), options);
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_SimFirstRenderNewCamera640x480)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
