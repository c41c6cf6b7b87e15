// Hand-eye (issue 7) per-frame costs against their OpenCV baselines, in the same run:
//  - the plate-corner refiner (handeye::refine_corner: edge points, two TLS lines, intersection)
//    vs cv::cornerSubPix on the same rendered 29 × 29 patches of a rounded, 1 mm thick plate at
//    45 mm; the counters also give each one's error against the true (front-face) corner;
//  - one servo measurement-and-update step of the uncalibrated loop (pseudo image error e with the
//    relative disparity, Broyden update of M, M⁻¹e) vs what a calibrated loop does instead per
//    frame: cv::triangulatePoints of F and T and their difference.
// Counters: ours_us, opencv_us, opencv_over_ours (> 1: ours is faster).
#include <benchmark/benchmark.h>
#include <time.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "stereoguide/handeye/corner_refiner.hpp"
#include "stereoguide/handeye/image_robot_map.hpp"
#include "stereoguide/handeye/relative_disparity.hpp"
#include "stereoguide/sim/active_head.hpp"

namespace {

using namespace stereoguide;

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

struct CornerPatch {
  cv::Mat image;
  cv::Rect rect;
  Eigen::Vector2d guess_px, truth_px;
};

// 16 patches of the plate's bottom-left corner at 45 mm, the plate shifted sub-pixel between them,
// guesses off by up to ±2 px (what the tracker's prediction gives).
const std::vector<CornerPatch>& patches() {
  static const std::vector<CornerPatch> p = [] {
    std::vector<CornerPatch> out;
    sim::ActiveHeadConfig hc;
    sim::Scene scene;
    scene.floor.enabled = false;
    scene.background_rgb = {0.72, 0.72, 0.70};
    sim::Plate plate;
    plate.thickness_m = 0.001;
    plate.corner_radius_m = 0.002;
    plate.T_world_plate.linear() << 0, 0, -1, -1, 0, 0, 0, 1, 0;  // facing the head
    scene.plates.push_back(plate);
    sim::ActiveHead head(hc, [&] { return scene; });
    for (auto cam : {robot::HeadCamera::left, robot::HeadCamera::right})
      head.set_pan_tilt(cam, head.pan_tilt_toward(cam, Eigen::Vector3d(2.0, 0, 0)));
    head.set_focal_mm(45);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> off(-2.0, 2.0);
    for (int k = 0; k < 16; ++k) {
      scene.plates[0].T_world_plate.translation() =
          Eigen::Vector3d(2.0, 0.05 + 0.0003 * k, -0.05 + 0.0002 * k);
      const Eigen::Vector2d q =
          *head.project(robot::HeadCamera::left, scene.plates[0].T_world_plate.translation());
      const Eigen::Vector2d guess = q + Eigen::Vector2d(off(rng), off(rng));
      const cv::Rect rect(static_cast<int>(std::lround(guess.x())) - 14,
                          static_cast<int>(std::lround(guess.y())) - 14, 29, 29);
      const robot::StereoPatches sp = head.capture_patches({rect}, {});
      out.push_back({sp.left[0].image, sp.left[0].rect, guess, q});
    }
    return out;
  }();
  return p;
}

void BM_CornerRefinerVsCornerSubPix(benchmark::State& state) {
  const auto& ps = patches();
  double ours = 0, theirs = 0, err_ours2 = 0, err_cv2 = 0;
  int n = 0, failed = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const CornerPatch& p = ps[i++ % ps.size()];
    const double t0 = thread_cpu_us();
    const handeye::CornerOutcome o = handeye::refine_corner(p.image, p.rect, p.guess_px);
    const double t1 = thread_cpu_us();
    cv::Mat grey;
    cv::cvtColor(p.image, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> pts{cv::Point2f(static_cast<float>(p.guess_px.x() - p.rect.x),
                                             static_cast<float>(p.guess_px.y() - p.rect.y))};
    cv::cornerSubPix(grey, pts, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
    const double t2 = thread_cpu_us();
    benchmark::DoNotOptimize(pts.data());
    ours += t1 - t0;
    theirs += t2 - t1;
    if (o) {
      err_ours2 += (o.value->q_px - p.truth_px).squaredNorm();
    } else {
      ++failed;
    }
    err_cv2 +=
        (Eigen::Vector2d(pts[0].x + p.rect.x, pts[0].y + p.rect.y) - p.truth_px).squaredNorm();
    ++n;
  }
  state.counters["ours_us"] = ours / n;
  state.counters["opencv_us"] = theirs / n;
  state.counters["opencv_over_ours"] = theirs / ours;
  state.counters["err_ours_px"] = std::sqrt(err_ours2 / std::max(1, n - failed));
  state.counters["err_opencv_px"] = std::sqrt(err_cv2 / n);
  state.counters["failed"] = failed;
}
BENCHMARK(BM_CornerRefinerVsCornerSubPix)->Iterations(320);

void BM_RsdMapStepVsTriangulatePoints(benchmark::State& state) {
  // A plausible 45 mm situation: F 20 mm above T at 2 m, pixels about the image centre.
  const handeye::StereoPixel t{{412.3, 301.7}, {355.9, 298.2}}, f{{411.8, 262.4}, {356.4, 259.1}};
  const handeye::ImageCentres centres{{383.5, 287.5}, {383.5, 287.5}};
  Eigen::Matrix3d M;
  M << 3900, 150, -300, -80, 3800, 400, 500, -60, 1700;
  handeye::ImageRobotMap map(M);
  const Eigen::Vector3d d(2e-4, -1e-4, 3e-4);
  // Calibrated baseline: projection matrices of a verging 940 mm rig.
  const double fx = 45.0 / (8.8 / 768);
  cv::Mat K = (cv::Mat_<double>(3, 3) << fx, 0, 383.5, 0, fx, 287.5, 0, 0, 1);
  cv::Mat Pl = K * cv::Mat::eye(3, 4, CV_64F);
  const double a = std::atan(0.47 / 2.0) * 2;
  cv::Mat Rt = (cv::Mat_<double>(3, 4) << std::cos(a), 0, -std::sin(a), -0.94 * std::cos(a / 2), 0,
                1, 0, 0, std::sin(a), 0, std::cos(a), -0.94 * std::sin(a / 2));
  cv::Mat Pr = K * Rt;
  cv::Mat ql =
      (cv::Mat_<double>(2, 2) << t.left_px.x(), f.left_px.x(), t.left_px.y(), f.left_px.y());
  cv::Mat qr =
      (cv::Mat_<double>(2, 2) << t.right_px.x(), f.right_px.x(), t.right_px.y(), f.right_px.y());
  double ours = 0, theirs = 0;
  int n = 0;
  for (auto _ : state) {
    const double t0 = thread_cpu_us();
    const auto e = handeye::pseudo_image_error(t, f, {}, centres);
    map.update({d, -M * d}, handeye::MapUpdate::broyden);
    const auto w = map.solve(*e.value);
    const double t1 = thread_cpu_us();
    cv::Mat X;
    cv::triangulatePoints(Pl, Pr, ql, qr, X);
    const cv::Mat Xt = X.col(0) / X.at<double>(3, 0), Xf = X.col(1) / X.at<double>(3, 1);
    const cv::Mat diff = Xt - Xf;
    const double t2 = thread_cpu_us();
    benchmark::DoNotOptimize(w);
    benchmark::DoNotOptimize(diff.data);
    ours += t1 - t0;
    theirs += t2 - t1;
    ++n;
  }
  state.counters["ours_us"] = ours / n;
  state.counters["opencv_us"] = theirs / n;
  state.counters["opencv_over_ours"] = theirs / ours;
}
BENCHMARK(BM_RsdMapStepVsTriangulatePoints)->Iterations(20000);

}  // namespace
