// BrownCamera project/undistort of 10k points against OpenCV's cv::projectPoints /
// cv::undistortPoints in the same run, one thread. Reported per benchmark (manual time = our
// thread CPU time):
//   ours_ns_per_point, opencv_ns_per_point, opencv_over_ours (> 1: ours is faster),
//   and for undistort the worst re-distortion residual of each result (pixels).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <opencv2/calib3d.hpp>
#include <random>
#include <vector>

#include "stereoguide/camera/brown_camera.hpp"

namespace stereoguide {
namespace {

// CPU time of this thread: the ratio stays meaningful on a loaded machine (wall time does not).
struct Clock {
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<Clock, duration>;
  static time_point now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return time_point(duration(static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec));
  }
};
constexpr int kPoints = 10000;

// Strong barrel distortion (k1 = −0.4, k2 = 0.2) on a 640×480 camera, the test suite's "k5_strong".
BrownCamera bench_camera() {
  BrownCamera c;
  c.fx = 580;
  c.fy = 585;
  c.cx = 318.2;
  c.cy = 243.1;
  c.model = DistortionModel::k5;
  c.dist = {-0.4, 0.2, 0.0015, -0.001, -0.05, 0, 0, 0};
  c.width = 640;
  c.height = 480;
  return c;
}

struct Data {
  BrownCamera camera = bench_camera();
  std::vector<Eigen::Vector3d> points;  // camera frame, imaging inside the image
  std::vector<cv::Point3d> points_cv;
  std::vector<Eigen::Vector2d> pixels;  // distorted pixels, uniform over the image
  std::vector<cv::Point2d> pixels_cv;
  Data() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-0.5, camera.width - 0.5),
        v(-0.5, camera.height - 0.5), z(0.5, 10);
    for (int i = 0; i < kPoints; ++i) {
      const Eigen::Vector2d q(u(rng), v(rng));
      pixels.push_back(q);
      pixels_cv.emplace_back(q.x(), q.y());
      const Eigen::Vector3d p = *camera.unproject({u(rng), v(rng)}) * z(rng);
      points.push_back(p);
      points_cv.emplace_back(p.x(), p.y(), p.z());
    }
  }
};

const Data& data() {
  static const Data d;
  return d;
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

void report(benchmark::State& state, double ours_s, double opencv_s) {
  const double n = static_cast<double>(state.iterations()) * kPoints;
  state.counters["ours_ns_per_point"] = ours_s / n * 1e9;
  state.counters["opencv_ns_per_point"] = opencv_s / n * 1e9;
  state.counters["opencv_over_ours"] = opencv_s / ours_s;
}

void BM_Project10k_vs_cvProjectPoints(benchmark::State& state) {
  const Data& d = data();
  const cv::Mat K = d.camera.camera_matrix(), D = d.camera.dist_coeffs();
  std::vector<Eigen::Vector2d> ours(kPoints);
  std::vector<cv::Point2d> theirs;
  double ours_s = 0, opencv_s = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    for (int i = 0; i < kPoints; ++i)
      ours[static_cast<size_t>(i)] = d.camera.project(d.points[static_cast<size_t>(i)]);
    benchmark::DoNotOptimize(ours.data());
    const auto t1 = Clock::now();
    cv::projectPoints(d.points_cv, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, theirs);
    benchmark::DoNotOptimize(theirs.data());
    const auto t2 = Clock::now();
    ours_s += seconds(t1 - t0);
    opencv_s += seconds(t2 - t1);
    state.SetIterationTime(seconds(t1 - t0));
  }
  report(state, ours_s, opencv_s);
}
BENCHMARK(BM_Project10k_vs_cvProjectPoints)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_ProjectWithJacobians10k_vs_cvProjectPointsJacobian(benchmark::State& state) {
  // Ours: q, d_q_d_p (2×3) and d_q_d_params (2×9). OpenCV: q and its 2N×(3+3+2+2+5) Jacobian.
  const Data& d = data();
  const cv::Mat K = d.camera.camera_matrix(), D = d.camera.dist_coeffs();
  std::vector<Eigen::Vector2d> ours(kPoints);
  Eigen::Matrix<double, 2, 3> d_q_d_p;
  Eigen::MatrixXd d_q_d_params(2, d.camera.num_params());
  double sink = 0;
  std::vector<cv::Point2d> theirs;
  cv::Mat jacobian;
  double ours_s = 0, opencv_s = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    for (int i = 0; i < kPoints; ++i) {
      ours[static_cast<size_t>(i)] =
          d.camera.project(d.points[static_cast<size_t>(i)], &d_q_d_p, &d_q_d_params);
      sink += d_q_d_p(0, 0) + d_q_d_params(1, 5);
    }
    benchmark::DoNotOptimize(sink);
    const auto t1 = Clock::now();
    cv::projectPoints(d.points_cv, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, theirs, jacobian);
    benchmark::DoNotOptimize(jacobian.data);
    const auto t2 = Clock::now();
    ours_s += seconds(t1 - t0);
    opencv_s += seconds(t2 - t1);
    state.SetIterationTime(seconds(t1 - t0));
  }
  report(state, ours_s, opencv_s);
}
BENCHMARK(BM_ProjectWithJacobians10k_vs_cvProjectPointsJacobian)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// Worst |distort(result) − input| in pixels, for undistorted results in the ideal camera's pixels.
double worst_residual_px(const BrownCamera& cam,
                         const std::vector<cv::Point2d>& undistorted_ideal_px) {
  const BrownCamera ideal = cam.without_distortion();
  double worst = 0;
  for (size_t i = 0; i < undistorted_ideal_px.size(); ++i) {
    const Eigen::Vector2d xy =
        ideal.pixel_to_normalized({undistorted_ideal_px[i].x, undistorted_ideal_px[i].y});
    worst = std::max(worst, (cam.normalized_to_pixel(cam.distort(xy)) - data().pixels[i]).norm());
  }
  return worst;
}

// range(0) = OpenCV iterations: 5 is cv::undistortPoints' default (fast, not converged under strong
// distortion); 100 with eps 1e-12 px converges to our accuracy.
void BM_Undistort10k_vs_cvUndistortPoints(benchmark::State& state) {
  const Data& d = data();
  const cv::Mat K = d.camera.camera_matrix(), D = d.camera.dist_coeffs();
  const int iterations = static_cast<int>(state.range(0));
  const cv::TermCriteria criteria =
      iterations == 5
          ? cv::TermCriteria(cv::TermCriteria::COUNT, 5, 0.01)
          : cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, iterations, 1e-12);
  const BrownCamera ideal = d.camera.without_distortion();
  std::vector<cv::Point2d> ours(kPoints), theirs;
  double ours_s = 0, opencv_s = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    for (int i = 0; i < kPoints; ++i) {
      const auto xy =
          d.camera.undistort(d.camera.pixel_to_normalized(d.pixels[static_cast<size_t>(i)]));
      const Eigen::Vector2d q = ideal.normalized_to_pixel(*xy);
      ours[static_cast<size_t>(i)] = {q.x(), q.y()};
    }
    benchmark::DoNotOptimize(ours.data());
    const auto t1 = Clock::now();
    cv::undistortPoints(d.pixels_cv, theirs, K, D, cv::noArray(), K, criteria);
    benchmark::DoNotOptimize(theirs.data());
    const auto t2 = Clock::now();
    ours_s += seconds(t1 - t0);
    opencv_s += seconds(t2 - t1);
    state.SetIterationTime(seconds(t1 - t0));
  }
  report(state, ours_s, opencv_s);
  state.counters["ours_worst_residual_px"] = worst_residual_px(d.camera, ours);
  state.counters["opencv_worst_residual_px"] = worst_residual_px(d.camera, theirs);
}
BENCHMARK(BM_Undistort10k_vs_cvUndistortPoints)
    ->Arg(5)
    ->Arg(100)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace stereoguide
