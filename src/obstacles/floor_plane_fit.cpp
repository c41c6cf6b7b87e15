#include "stereoguide/obstacles/floor_plane_fit.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/features/sad_matcher.hpp"
#include "stereoguide/geometry/triangulation.hpp"

namespace stereoguide::obstacles {

namespace {

cv::Mat to_gray(const cv::Mat& img) {
  if (img.channels() == 1) return img;
  cv::Mat g;
  cv::cvtColor(img, g, cv::COLOR_BGR2GRAY);
  return g;
}

// Least-squares plane through points: normal = smallest-eigenvalue eigenvector of the scatter.
std::pair<Eigen::Vector3d, double> fit_plane(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) S += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  Eigen::Vector3d n = es.eigenvectors().col(0).normalized();
  double d = -n.dot(c);
  if (d < 0) {  // orient toward the camera (origin): n·0 + d > 0
    n = -n;
    d = -d;
  }
  return {n, d};
}

}  // namespace

Result<FloorFit> estimate_floor_plane_from_stereo(const StereoRig& rig, const cv::Mat& left,
                                                  const cv::Mat& right,
                                                  const FloorFitOptions& options) {
  auto fail = [](const std::string& why) { return Failure{FailureKind::degenerate, why}; };
  if (left.size() != rig.image_size() || right.size() != rig.image_size())
    throw Error("image size differs from the rig's image_width × image_height", "floor fit");
  const cv::Mat lg = to_gray(left), rg = to_gray(right);
  const int top = static_cast<int>((1.0 - options.image_fraction_below) * lg.rows);
  cv::Mat mask = cv::Mat::zeros(lg.size(), CV_8U);
  mask(cv::Rect(0, top, lg.cols, lg.rows - top)).setTo(255);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(lg, corners, options.max_points, 0.01, 10, mask, 5);
  features::SadOptions so;
  so.min_depth_m = options.min_depth_m;
  so.max_depth_m = options.max_depth_m;
  so.max_cost_ratio = 0.9;
  std::vector<Eigen::Vector3d> pts;
  for (const auto& c : corners) {
    const Eigen::Vector2d ql(c.x, c.y);
    const auto m = features::match_point_sad(rig, lg, rg, ql, so);
    if (!m || m->at_search_limit) continue;
    if (const auto sp = triangulate_linear(rig, ql, m->q_right_px)) pts.push_back(sp->p_left);
  }
  if (pts.size() < 10)
    return fail("too few matched points on the floor (" + std::to_string(pts.size()) + ")");
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  std::vector<int> best_in;
  for (int it = 0; it < options.ransac_iterations; ++it) {
    const auto &a = pts[pick(rng)], &b = pts[pick(rng)], &c = pts[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    const double d = -n.dot(a);
    std::vector<int> in;
    for (int k = 0; k < static_cast<int>(pts.size()); ++k)
      if (std::abs(n.dot(pts[k]) + d) < options.inlier_m) in.push_back(k);
    if (in.size() > best_in.size()) best_in = std::move(in);
  }
  if (best_in.size() < 8) return fail("no plane with enough inliers");
  std::vector<Eigen::Vector3d> inl;
  for (int k : best_in) inl.push_back(pts[k]);
  auto [n, d] = fit_plane(inl);
  // One re-selection of inliers with the refined plane.
  inl.clear();
  for (const auto& p : pts)
    if (std::abs(n.dot(p) + d) < options.inlier_m) inl.push_back(p);
  if (inl.size() < 8) return fail("no plane with enough inliers");
  std::tie(n, d) = fit_plane(inl);
  FloorFit fit;
  fit.plane.normal_left = n;
  fit.plane.d_m = d;
  fit.matched_points = static_cast<int>(pts.size());
  fit.inliers = static_cast<int>(inl.size());
  double ss = 0;
  for (const auto& p : inl) ss += std::pow(n.dot(p) + d, 2);
  fit.rms_m = std::sqrt(ss / inl.size());
  fit.inlier_points_left_m = inl;
  if (rig.ground) {
    fit.normal_angle_deg =
        std::acos(std::clamp(n.dot(rig.ground->normal_left), -1.0, 1.0)) * 180 / kPi;
    fit.height_difference_m = d - rig.ground->d_m;
  }
  return fit;
}

}  // namespace stereoguide::obstacles
