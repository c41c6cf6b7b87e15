// BrownCamera against OpenCV (cv::projectPoints, cv::undistortPoints), round trips, every Jacobian
// against central differences, and the edges of the model's domain (METHODS A1).
#include "stereoguide/camera/brown_camera.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <random>
#include <string>
#include <vector>

#include "stereoguide/core/error.hpp"

namespace stereoguide {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct NamedCamera {
  std::string name;
  BrownCamera camera;
};

BrownCamera make_camera(double fx, double fy, double cx, double cy, DistortionModel model,
                        std::array<double, 8> dist, int width = 640, int height = 480) {
  BrownCamera c;
  c.fx = fx;
  c.fy = fy;
  c.cx = cx;
  c.cy = cy;
  c.model = model;
  c.dist = dist;
  c.width = width;
  c.height = height;
  return c;
}

// 4, 5 and 8 coefficients; strong barrel distortion (k1 = −0.4, k2 = 0.2), a wide-angle lens whose
// image corners reach r ≈ 1.4 (normalised), and the rational model.
std::vector<NamedCamera> test_cameras() {
  return {
      {"k4_moderate", make_camera(600, 610, 320.3, 239.7, DistortionModel::k4,
                                  {-0.3, 0.1, 0.001, -0.002, 0, 0, 0, 0})},
      {"k5_strong", make_camera(580, 585, 318.2, 243.1, DistortionModel::k5,
                                {-0.4, 0.2, 0.0015, -0.001, -0.05, 0, 0, 0})},
      {"k5_strong_wide", make_camera(350, 350, 321, 238, DistortionModel::k5,
                                     {-0.4, 0.2, 0.0005, 0.0008, -0.02, 0, 0, 0})},
      {"k8_rational", make_camera(500, 498, 330, 250, DistortionModel::k8,
                                  {-0.4, 0.2, 0.001, -0.002, 0.05, 0.1, -0.05, 0.02})},
      {"k8_rational_strong", make_camera(420, 421, 316, 244, DistortionModel::k8,
                                         {1.2, 0.3, 0.0007, 0.0012, 0.01, 1.6, 0.5, 0.05})},
      {"k5_pincushion", make_camera(700, 700, 320, 240, DistortionModel::k5,
                                    {0.25, 0.05, -0.001, 0.001, 0.01, 0, 0, 0})},
  };
}

// Pixels over the whole image, including its borders u ∈ [−0.5, W − 0.5], v ∈ [−0.5, H − 0.5].
std::vector<Eigen::Vector2d> dense_pixel_grid(const BrownCamera& c, double step_px = 4.0) {
  std::vector<Eigen::Vector2d> q;
  for (double v = -0.5;; v += step_px) {
    const double vv = std::min(v, c.height - 0.5);
    for (double u = -0.5;; u += step_px) {
      const double uu = std::min(u, c.width - 0.5);
      q.emplace_back(uu, vv);
      if (uu >= c.width - 0.5) break;
    }
    if (vv >= c.height - 0.5) break;
  }
  return q;
}

TEST(BrownCamera, ProjectMatchesOpenCvProjectPointsOverTheWholeImage) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> depth(0.3, 20.0);
  for (const auto& [name, cam] : test_cameras()) {
    std::vector<cv::Point3d> points;
    std::vector<Eigen::Vector2d> ours;
    for (const auto& q : dense_pixel_grid(cam)) {
      const auto ray = cam.unproject(q);
      ASSERT_TRUE(ray.has_value()) << name << " pixel " << q.transpose();
      const Eigen::Vector3d p = *ray * depth(rng);
      points.emplace_back(p.x(), p.y(), p.z());
      ours.push_back(cam.project(p));
    }
    std::vector<cv::Point2d> theirs;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cam.camera_matrix(),
                      cam.dist_coeffs(), theirs);
    double max_err_px = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      max_err_px =
          std::max(max_err_px, std::hypot(ours[i].x() - theirs[i].x, ours[i].y() - theirs[i].y));
    }
    std::printf("[measure] project vs cv::projectPoints %-20s points %zu max error %.3g px\n",
                name.c_str(), points.size(), max_err_px);
    EXPECT_LT(max_err_px, 1e-9) << name;
  }
}

TEST(BrownCamera, UndistortMatchesOpenCvUndistortPointsOverTheWholeImage) {
  // OpenCV's fixed-point iteration, run to convergence (many iterations, tiny eps). Both results
  // are expressed as pixels of the ideal (distortion-free) camera, P = K.
  const cv::TermCriteria converged(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 400, 1e-15);
  for (const auto& [name, cam] : test_cameras()) {
    const auto grid = dense_pixel_grid(cam);
    std::vector<cv::Point2d> distorted;
    for (const auto& q : grid) distorted.emplace_back(q.x(), q.y());
    std::vector<cv::Point2d> theirs;
    const cv::Mat K = cam.camera_matrix();
    cv::undistortPoints(distorted, theirs, K, cam.dist_coeffs(), cv::noArray(), K, converged);
    const BrownCamera ideal = cam.without_distortion();
    double max_err_px = 0, max_opencv_residual_px = 0;
    for (size_t i = 0; i < grid.size(); ++i) {
      const auto xy_u = cam.undistort(cam.pixel_to_normalized(grid[i]));
      ASSERT_TRUE(xy_u.has_value()) << name << " pixel " << grid[i].transpose();
      const Eigen::Vector2d ours = ideal.normalized_to_pixel(*xy_u);
      max_err_px = std::max(max_err_px, std::hypot(ours.x() - theirs[i].x, ours.y() - theirs[i].y));
      // How well OpenCV itself converged: re-distort its answer.
      const Eigen::Vector2d xy_theirs = ideal.pixel_to_normalized({theirs[i].x, theirs[i].y});
      const Eigen::Vector2d back = cam.normalized_to_pixel(cam.distort(xy_theirs));
      max_opencv_residual_px = std::max(max_opencv_residual_px, (back - grid[i]).norm());
    }
    std::printf(
        "[measure] undistort vs cv::undistortPoints %-20s points %zu max error %.3g px "
        "(OpenCV's own residual %.3g px)\n",
        name.c_str(), grid.size(), max_err_px, max_opencv_residual_px);
    EXPECT_LT(max_err_px, 1e-9) << name;
  }
}

TEST(BrownCamera, UnprojectThenProjectRoundTripsTo1e10Px) {
  for (const auto& [name, cam] : test_cameras()) {
    double max_err_px = 0;
    for (const auto& q : dense_pixel_grid(cam, 2.0)) {
      const auto ray = cam.unproject(q);
      ASSERT_TRUE(ray.has_value()) << name << " pixel " << q.transpose();
      EXPECT_EQ(ray->z(), 1.0);
      max_err_px = std::max(max_err_px, (cam.project(*ray * 3.7) - q).norm());
    }
    std::printf("[measure] project(unproject(q)) - q %-20s max %.3g px\n", name.c_str(),
                max_err_px);
    EXPECT_LT(max_err_px, 1e-10) << name;
  }
}

TEST(BrownCamera, ProjectThenUnprojectRecoversTheRay) {
  std::mt19937 rng(11);
  for (const auto& [name, cam] : test_cameras()) {
    const BrownCamera ideal = cam.without_distortion();
    double max_err_px = 0;
    for (const auto& q : dense_pixel_grid(cam, 8.0)) {
      // A point whose ideal image is inside the undistorted image extent.
      const Eigen::Vector3d p =
          *cam.unproject(q) * std::uniform_real_distribution<double>(0.5, 10)(rng);
      const auto ray = cam.unproject(cam.project(p));
      ASSERT_TRUE(ray.has_value());
      max_err_px = std::max(max_err_px, (ideal.normalized_to_pixel(ray->head<2>()) -
                                         ideal.normalized_to_pixel(p.head<2>() / p.z()))
                                            .norm());
    }
    EXPECT_LT(max_err_px, 1e-10) << name;
  }
}

// ---- Jacobians against central differences -------------------------------------------------

// Central difference of f: R^n → R^m at x with per-coordinate step h.
template <int M, int N, class F>
Eigen::Matrix<double, M, N> numerical_jacobian(const F& f, const Eigen::Matrix<double, N, 1>& x,
                                               double h) {
  Eigen::Matrix<double, M, N> J;
  for (int j = 0; j < N; ++j) {
    Eigen::Matrix<double, N, 1> plus = x, minus = x;
    const double step = h * std::max(1.0, std::abs(x[j]));
    plus[j] += step;
    minus[j] -= step;
    J.col(j) = (f(plus) - f(minus)) / (2 * step);
  }
  return J;
}

// Max entry-wise |A − B| / (1 + |A|).
template <class A, class B>
double relative_error(const A& analytic, const B& numeric) {
  return ((analytic - numeric).array().abs() / (1 + analytic.array().abs())).maxCoeff();
}

std::vector<Eigen::Vector3d> jacobian_test_points(const BrownCamera& cam) {
  std::vector<Eigen::Vector3d> points = {{0, 0, 2.0}, {1e-9, -1e-9, 1.0}, {0.01, 0.0, 1.0}};
  for (const auto& q : dense_pixel_grid(cam, 80.0)) points.push_back(*cam.unproject(q) * 2.5);
  return points;
}

TEST(BrownCamera, DistortJacobiansMatchCentralDifferences) {
  for (const auto& [name, cam] : test_cameras()) {
    double worst_xu = 0, worst_dist = 0;
    for (const auto& p : jacobian_test_points(cam)) {
      const Eigen::Vector2d xy_u = p.head<2>() / p.z();
      Eigen::Matrix2d d_xd_d_xu;
      Eigen::Matrix<double, 2, 8> d_xd_d_dist;
      cam.distort(xy_u, &d_xd_d_xu, &d_xd_d_dist);
      const Eigen::Matrix2d num_xu = numerical_jacobian<2, 2>(
          [&](const Eigen::Vector2d& x) { return cam.distort(x); }, xy_u, 1e-6);
      worst_xu = std::max(worst_xu, relative_error(d_xd_d_xu, num_xu));
      // Differentiate w.r.t. all 8 coefficients of a rational camera, the model's leading ones
      // otherwise.
      BrownCamera varied = cam;
      const int n = static_cast<int>(cam.model);
      Eigen::Matrix<double, 8, 1> k =
          Eigen::Map<const Eigen::Matrix<double, 8, 1>>(cam.dist.data());
      const Eigen::Matrix<double, 2, 8> num_dist = numerical_jacobian<2, 8>(
          [&](const Eigen::Matrix<double, 8, 1>& kk) {
            for (int i = 0; i < 8; ++i) varied.dist[static_cast<size_t>(i)] = kk[i];
            return varied.distort(xy_u);
          },
          k, 1e-6);
      worst_dist =
          std::max(worst_dist, relative_error(d_xd_d_dist.leftCols(n), num_dist.leftCols(n)));
    }
    std::printf(
        "[measure] Jacobians %-20s d_xd_d_xu %.2g d_xd_d_dist %.2g (max relative error vs central "
        "differences)\n",
        name.c_str(), worst_xu, worst_dist);
    EXPECT_LT(worst_xu, 1e-7) << name;
    EXPECT_LT(worst_dist, 1e-7) << name;
  }
}

TEST(BrownCamera, ProjectJacobiansMatchCentralDifferences) {
  for (const auto& [name, cam] : test_cameras()) {
    double worst_p = 0, worst_params = 0;
    for (const auto& p : jacobian_test_points(cam)) {
      Eigen::Matrix<double, 2, 3> d_q_d_p;
      Eigen::MatrixXd d_q_d_params;
      cam.project(p, &d_q_d_p, &d_q_d_params);
      ASSERT_EQ(d_q_d_params.rows(), 2);
      ASSERT_EQ(d_q_d_params.cols(), cam.num_params());
      const Eigen::Matrix<double, 2, 3> num_p = numerical_jacobian<2, 3>(
          [&](const Eigen::Vector3d& x) { return cam.project(x); }, p, 1e-6);
      // Scale to pixels per metre at unit depth so the tolerance means the same for all points.
      worst_p = std::max(worst_p, relative_error(d_q_d_p / cam.fx, num_p / cam.fx));

      // Parameters fx fy cx cy k1 k2 p1 p2 k3 [k4 k5 k6].
      const int n = cam.num_params();
      Eigen::Matrix<double, 12, 1> theta = Eigen::Matrix<double, 12, 1>::Zero();
      theta.head<4>() << cam.fx, cam.fy, cam.cx, cam.cy;
      for (int i = 0; i < 8; ++i) theta[4 + i] = cam.dist[static_cast<size_t>(i)];
      BrownCamera varied = cam;
      const Eigen::Matrix<double, 2, 12> num_params = numerical_jacobian<2, 12>(
          [&](const Eigen::Matrix<double, 12, 1>& t) {
            varied.fx = t[0];
            varied.fy = t[1];
            varied.cx = t[2];
            varied.cy = t[3];
            for (int i = 0; i < 8; ++i) varied.dist[static_cast<size_t>(i)] = t[4 + i];
            return varied.project(p);
          },
          theta, 1e-5);
      worst_params = std::max(worst_params, relative_error(d_q_d_params, num_params.leftCols(n)));
    }
    std::printf(
        "[measure] Jacobians %-20s d_q_d_p %.2g d_q_d_params %.2g (max relative error vs central "
        "differences)\n",
        name.c_str(), worst_p, worst_params);
    EXPECT_LT(worst_p, 1e-7) << name;
    EXPECT_LT(worst_params, 1e-7) << name;
  }
}

// ---- The edges of the domain ----------------------------------------------------------------

TEST(BrownCamera, OpticalAxisMapsToThePrincipalPointAndBack) {
  for (const auto& [name, cam] : test_cameras()) {
    const Eigen::Vector2d q = cam.project({0, 0, 3.0});
    EXPECT_EQ(q, Eigen::Vector2d(cam.cx, cam.cy)) << name;
    const auto ray = cam.unproject({cam.cx, cam.cy});
    ASSERT_TRUE(ray.has_value()) << name;
    EXPECT_EQ(*ray, Eigen::Vector3d(0, 0, 1)) << name;
    Eigen::Matrix<double, 2, 3> J;
    cam.project({0, 0, 3.0}, &J);
    // On the axis the distortion's differential is the identity: J = [fx/Z 0 0; 0 fy/Z 0].
    EXPECT_NEAR(J(0, 0), cam.fx / 3.0, 1e-12) << name;
    EXPECT_NEAR(J(1, 1), cam.fy / 3.0, 1e-12) << name;
    EXPECT_NEAR(J(0, 1), 0, 1e-12);
    EXPECT_NEAR(J(0, 2), 0, 1e-12);
  }
}

TEST(BrownCamera, NonFiniteInputIsNulloptNotGarbage) {
  for (const auto& [name, cam] : test_cameras()) {
    EXPECT_FALSE(cam.unproject({kNaN, 100}).has_value()) << name;
    EXPECT_FALSE(cam.unproject({100, kInf}).has_value()) << name;
    EXPECT_FALSE(cam.undistort({kNaN, kNaN}).has_value()) << name;
    EXPECT_FALSE(cam.project_if_in_front({kNaN, 0, 1}).has_value()) << name;
    EXPECT_FALSE(cam.project_if_in_front({0, 0, kNaN}).has_value()) << name;
    EXPECT_FALSE(cam.project_if_in_front({0, 0, 0}).has_value()) << name;
    EXPECT_FALSE(cam.project_if_in_front({0.1, 0.2, -1}).has_value()) << name;
    EXPECT_TRUE(cam.project_if_in_front({0.1, 0.2, 1}).has_value()) << name;
  }
  // No distortion takes a shortcut; it must still refuse NaN.
  const BrownCamera pinhole = test_cameras()[0].camera.without_distortion();
  EXPECT_FALSE(pinhole.unproject({kNaN, 0}).has_value());
}

TEST(BrownCamera, FarOutsideTheValidDomainIsNullopt) {
  // Barrel k1 = −0.4 alone: r_d = r (1 − 0.4 r²) peaks at r = 1/√1.2, r_d ≈ 0.609. No lens images
  // beyond that; a pixel there has no undistorted position.
  const BrownCamera barrel =
      make_camera(500, 500, 320, 240, DistortionModel::k5, {-0.4, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(barrel.undistort({0.55, 0}).has_value());
  EXPECT_FALSE(barrel.undistort({0.7, 0}).has_value());
  EXPECT_FALSE(barrel.undistort({1.0, 1.0}).has_value());
  EXPECT_FALSE(barrel.unproject({320 + 500 * 3.0, 240}).has_value());
  EXPECT_FALSE(barrel.undistort({1e8, -1e8}).has_value());
}

TEST(BrownCamera, RootBeyondTheLensFoldIsRefused) {
  // k1 = −1, k2 = 0.3: g(r) = r − r³ + 0.3 r⁵ rises to 0.41 (r ≈ 0.65), falls to 0.21 (r ≈ 1.26),
  // then rises again. r_d = 0.6 has a root only on the third branch (r ≈ 1.58), where det J > 0 and
  // the radial factor is positive — a naive "Newton converged, det > 0" test would accept it.
  const BrownCamera folded =
      make_camera(400, 400, 320, 240, DistortionModel::k5, {-1.0, 0.3, 0, 0, 0, 0, 0, 0});
  auto g = [](double r) { return r - r * r * r + 0.3 * std::pow(r, 5); };
  double lo = 1.3, hi = 2.0;  // bisection for the far root
  for (int i = 0; i < 200; ++i) ((g(0.5 * (lo + hi)) < 0.6) ? lo : hi) = 0.5 * (lo + hi);
  const Eigen::Vector2d far_root(lo, 0);
  Eigen::Matrix2d J;
  const Eigen::Vector2d xy_d = folded.distort(far_root, &J);
  ASSERT_NEAR(xy_d.x(), 0.6, 1e-12);
  ASSERT_GT(J.determinant(), 0);
  EXPECT_FALSE(folded.undistort(xy_d).has_value());
  // Inside the first branch it still inverts.
  const auto inside = folded.undistort(folded.distort({0.3, 0.2}));
  ASSERT_TRUE(inside.has_value());
  EXPECT_NEAR((*inside - Eigen::Vector2d(0.3, 0.2)).norm(), 0, 1e-14);
}

TEST(BrownCamera, UnusedTrailingCoefficientsAreIgnoredLikeOpenCvDoes) {
  // A k4 camera carrying a stray k3 must behave like the 4 coefficients dist_coeffs() hands OpenCV.
  BrownCamera cam =
      make_camera(600, 600, 320, 240, DistortionModel::k4, {-0.2, 0.05, 0, 0, 0.7, 0.3, 0, 0});
  BrownCamera clean = cam;
  clean.dist[4] = clean.dist[5] = 0;
  const Eigen::Vector3d p(0.4, -0.3, 1.0);
  EXPECT_EQ(cam.project(p), clean.project(p));
  EXPECT_EQ(cam.dist_coeffs().total(), 4u);
  BrownCamera none =
      make_camera(600, 600, 320, 240, DistortionModel::k4, {0, 0, 0, 0, 0.5, 0, 0, 0});
  EXPECT_FALSE(none.has_distortion());
}

TEST(BrownCamera, FromOpenCvReadsShapesAndRefusesBadOnes) {
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 600, 0, 320, 0, 610, 240, 0, 0, 1);
  for (int n : {4, 5, 8}) {
    cv::Mat D = cv::Mat::zeros(1, n, CV_64F);
    D.at<double>(0, 0) = -0.2;
    const BrownCamera c = BrownCamera::from_opencv(K, D.t(), {640, 480}, "x");
    EXPECT_EQ(static_cast<int>(c.model), n);
    EXPECT_EQ(c.dist[0], -0.2);
    EXPECT_EQ(cv::norm(c.camera_matrix(), K, cv::NORM_INF), 0);
  }
  // 14 coefficients as stereoCalibrate returns with CALIB_RATIONAL_MODEL: zero tail accepted.
  cv::Mat D14 = cv::Mat::zeros(1, 14, CV_64F);
  D14.at<double>(0, 5) = 0.1;
  EXPECT_EQ(BrownCamera::from_opencv(K, D14, {640, 480}).model, DistortionModel::k8);
  D14.at<double>(0, 9) = 1e-3;
  EXPECT_THROW(BrownCamera::from_opencv(K, D14, {640, 480}), Error);
  EXPECT_THROW(BrownCamera::from_opencv(K, cv::Mat::zeros(1, 6, CV_64F), {640, 480}), Error);
  EXPECT_THROW(BrownCamera::from_opencv(cv::Mat::eye(2, 3, CV_64F), cv::Mat(), {640, 480}), Error);
  cv::Mat K_neg = K.clone();
  K_neg.at<double>(1, 1) = -610;
  EXPECT_THROW(BrownCamera::from_opencv(K_neg, cv::Mat(), {640, 480}), Error);
  cv::Mat K_nan = K.clone();
  K_nan.at<double>(0, 2) = kNaN;
  EXPECT_THROW(BrownCamera::from_opencv(K_nan, cv::Mat(), {640, 480}), Error);
  try {
    BrownCamera::from_opencv(K_neg, cv::Mat(), {640, 480}, "rig.yaml:M2");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "rig.yaml:M2");
  }
}

TEST(BrownCamera, ZoomScalesFocalLengthsAboutThePrincipalPoint) {
  const BrownCamera cam = test_cameras()[1].camera;
  const BrownCamera z = cam.zoomed(1.8);
  EXPECT_DOUBLE_EQ(z.fx, 1.8 * cam.fx);
  EXPECT_DOUBLE_EQ(z.fy, 1.8 * cam.fy);
  EXPECT_EQ(z.cx, cam.cx);
  EXPECT_EQ(z.project({0, 0, 1}), cam.project({0, 0, 1}));
}

}  // namespace
}  // namespace stereoguide
