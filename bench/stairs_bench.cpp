// Full `stairs` pipeline on one 640×480 pair vs OpenCV StereoSGBM (3-way) + plane fit on the same
// pair (rectification remap, SGBM, reprojection, least-squares plane of the stair-coloured pixels).
// Counters: ours_ms, sgbm_ms, sgbm_over_ours (> 1 means ours is faster; issue 4 target ≥ 20),
// and our per-stage times (colour, off_plane, edges, hough, lines, matching). Times are the
// thread's CPU time (clock_gettime(CLOCK_THREAD_CPUTIME_ID)), so that other processes on a shared
// machine do not inflate either side; one thread (cv::setNumThreads(1)), as on the robot.
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <ctime>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/stairs/stair_detector.hpp"

namespace {

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

struct Fixture {
  stereoguide::StereoRig rig;
  stereoguide::sim::StereoImages img;
  cv::Mat map1x, map1y, map2x, map2y, Q;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.rig = stereoguide::sim::humanoid_head_rig();
    const auto T = stereoguide::sim::humanoid_head_pose();
    x.rig.ground = stereoguide::sim::ground_plane_in_camera(T);
    auto o = stereoguide::sim::default_render_options(1);
    o.noise_sigma = 1.5;
    x.img = stereoguide::sim::render_stereo(stereoguide::sim::default_stair_scene(2.0, 10.0, 3),
                                            x.rig, T, o);
    cv::Mat R1, R2, P1, P2, Rm, Tm;
    cv::Mat Rcv(3, 3, CV_64F), Tcv(3, 1, CV_64F);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) Rcv.at<double>(r, c) = x.rig.T_right_left.linear()(r, c);
      Tcv.at<double>(r) = x.rig.T_right_left.translation()(r);
    }
    const cv::Size size = x.rig.image_size();
    cv::stereoRectify(x.rig.left.camera_matrix(), x.rig.left.dist_coeffs(),
                      x.rig.right.camera_matrix(), x.rig.right.dist_coeffs(), size, Rcv, Tcv, R1,
                      R2, P1, P2, x.Q, cv::CALIB_ZERO_DISPARITY, 0);
    cv::initUndistortRectifyMap(x.rig.left.camera_matrix(), x.rig.left.dist_coeffs(), R1, P1, size,
                                CV_32F, x.map1x, x.map1y);
    cv::initUndistortRectifyMap(x.rig.right.camera_matrix(), x.rig.right.dist_coeffs(), R2, P2,
                                size, CV_32F, x.map2x, x.map2y);
    return x;
  }();
  return f;
}

void BM_StairsVsSgbmPlaneFit(benchmark::State& state) {
  const Fixture& f = fixture();
  cv::setNumThreads(1);  // one core, as on the robot (issue 4 "Speed")
  auto sgbm = cv::StereoSGBM::create(0, 64, 5, 8 * 3 * 25, 32 * 3 * 25, 1, 0, 10, 100, 2,
                                     cv::StereoSGBM::MODE_SGBM_3WAY);
  double ours = 0, theirs = 0;
  bool found = false;
  stereoguide::stairs::StairTiming stages;
  for (auto _ : state) {
    const double t0 = thread_cpu_ms();
    const auto obs = stereoguide::stairs::detect_stairs(f.rig, f.img.left, f.img.right);
    const double t1 = thread_cpu_ms();
    cv::Mat l, r, lg, rg, disp, xyz, hsv, mask;
    cv::remap(f.img.left, l, f.map1x, f.map1y, cv::INTER_LINEAR);
    cv::remap(f.img.right, r, f.map2x, f.map2y, cv::INTER_LINEAR);
    cv::cvtColor(l, lg, cv::COLOR_BGR2GRAY);
    cv::cvtColor(r, rg, cv::COLOR_BGR2GRAY);
    sgbm->compute(lg, rg, disp);
    cv::Mat dispf;
    disp.convertTo(dispf, CV_32F, 1.0 / 16);
    cv::reprojectImageTo3D(dispf, xyz, f.Q, true);
    cv::cvtColor(l, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(35, 70, 30), cv::Scalar(90, 255, 255), mask);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    int n = 0;
    for (int v = 0; v < xyz.rows; ++v)
      for (int u = 0; u < xyz.cols; ++u) {
        if (!mask.at<unsigned char>(v, u) || dispf.at<float>(v, u) <= 0) continue;
        const cv::Vec3f p = xyz.at<cv::Vec3f>(v, u);
        const Eigen::Vector3d q(p[0], p[1], p[2]);
        c += q;
        S += q * q.transpose();
        ++n;
      }
    if (n > 3) {
      c /= n;
      S = S / n - c * c.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
      benchmark::DoNotOptimize(es.eigenvectors());
    }
    const double t2 = thread_cpu_ms();
    found = obs.found;
    ours += t1 - t0;
    theirs += t2 - t1;
    stages.colour_ms += obs.timing.colour_ms;
    stages.off_plane_ms += obs.timing.off_plane_ms;
    stages.edges_ms += obs.timing.edges_ms;
    stages.hough_ms += obs.timing.hough_ms;
    stages.lines_ms += obs.timing.lines_ms;
    stages.matching_ms += obs.timing.matching_ms;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["ours_ms"] = ours / it;
  state.counters["sgbm_ms"] = theirs / it;
  state.counters["sgbm_over_ours"] = theirs / ours;
  state.counters["found"] = found ? 1 : 0;
  // Stage times from the pipeline's own (wall-clock) timing_ms, for the breakdown.
  state.counters["colour_ms"] = stages.colour_ms / it;
  state.counters["off_plane_ms"] = stages.off_plane_ms / it;
  state.counters["edges_ms"] = stages.edges_ms / it;
  state.counters["hough_ms"] = stages.hough_ms / it;
  state.counters["lines_ms"] = stages.lines_ms / it;
  state.counters["matching_ms"] = stages.matching_ms / it;
}
BENCHMARK(BM_StairsVsSgbmPlaneFit)->Unit(benchmark::kMillisecond)->Iterations(30);

}  // namespace
