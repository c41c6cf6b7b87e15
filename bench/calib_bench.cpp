// `--method ekf` against `--method opencv` on OpenCV's stereo sample set, same corners (issue 3).
// The OpenCV baseline (calibrateCamera ×2 + stereoCalibrate CALIB_FIX_INTRINSIC) runs in the same
// process; the ratio is reported as the counter ekf_over_opencv.
#include <benchmark/benchmark.h>

#include <chrono>

#include "stereoguide/calib/stereo_calibration.hpp"

namespace {

using namespace stereoguide::calib;

const StereoCornerSet& corners() {
  static const StereoCornerSet set = [] {
    const std::string dir = std::string(SG_TEST_DATA_DIR) + "/opencv-samples/";
    return detect_stereo_corners(expand_image_glob(dir + "left*.jpg", "left"),
                                 expand_image_glob(dir + "right*.jpg", "right"),
                                 BoardSpec{9, 6, 0.025}, 3,
                                 SubpixWindow::fixed);  // OpenCV sample reference
  }();
  return set;
}

double seconds_of(CalibrationMethod m) {
  const auto t0 = std::chrono::steady_clock::now();
  benchmark::DoNotOptimize(calibrate_stereo(corners(), BoardSpec{9, 6, 0.025}, m));
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Iteration time = the EKF's; the OpenCV baseline is timed on the same corners in the same loop.
void BM_CalibrateStereo_EkfVsOpenCv(benchmark::State& state) {
  double ekf_s = 0, ocv_s = 0;
  for (auto _ : state) {
    const double e = seconds_of(CalibrationMethod::ekf);
    const double o = seconds_of(CalibrationMethod::opencv);
    state.SetIterationTime(e);
    ekf_s += e;
    ocv_s += o;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["ekf_ms"] = 1e3 * ekf_s / n;
  state.counters["opencv_ms"] = 1e3 * ocv_s / n;
  state.counters["ekf_over_opencv"] = ekf_s / ocv_s;
}
BENCHMARK(BM_CalibrateStereo_EkfVsOpenCv)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
