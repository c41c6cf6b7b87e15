// Renderer checks against analytic truth: edge positions, silhouette areas, Lambert shading,
// determinism, ROI equivalence, the ray-table cache and thread safety.
#include "stereoguide/sim/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "stereoguide/geometry/poses.hpp"
#include "stereoguide/sim/default_scenes.hpp"
#include "stereoguide/sim/truth.hpp"

namespace stereoguide::sim {
namespace {

BrownCamera pinhole(int width = 320, int height = 240, double f = 300) {
  BrownCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = f;
  c.cx = (width - 1) / 2.0;
  c.cy = (height - 1) / 2.0;
  return c;
}

// A scene with no floor and flat (unshaded) light, so each surface has one colour.
Scene flat_scene() {
  Scene s;
  s.floor.enabled = false;
  s.background_rgb = Eigen::Vector3d(0.2, 0.2, 0.2);
  s.lighting.ambient = 1.0;
  s.lighting.diffuse = 0.0;
  return s;
}

// Fraction of each pixel covered by a surface of colour `fg` over background `bg` (green channel).
double coverage_sum(const cv::Mat& image, double bg, double fg) {
  double sum = 0;
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) sum += (image.at<cv::Vec3b>(v, u)[1] - bg) / (fg - bg);
  return sum;
}

TEST(Renderer, BoxEdgeLandsWhereThePinholeProjectsIt) {
  // A box whose front face is the plane z = 2 of the camera, spanning x ≤ X_e: its right edge
  // projects to u_e = cx + f X_e / z (the right side face looks away from the camera, so the
  // silhouette is that edge). The box fraction summed along a row from pixel u0 (inside the box)
  // gives the edge: Σ frac = u_e − (u0 − ½). n×n samples in n-rooks order resolve it to 1/n².
  const BrownCamera cam = pinhole();
  Scene scene = flat_scene();
  Box box;
  box.size_m = Eigen::Vector3d(1.0, 1.0, 0.5);
  box.material.albedo_rgb = Eigen::Vector3d(0.8, 0.8, 0.8);
  for (const double x_edge_m : {0.0123, 0.0371, 0.0052}) {
    box.T_world_box.translation() = Eigen::Vector3d(x_edge_m - 0.5, 0, 2.25);
    scene.boxes = {box};
    RenderOptions o;
    o.supersample = 4;
    const cv::Mat image = render_view(scene, cam, Eigen::Isometry3d::Identity(), o);
    const double u_edge = cam.cx + cam.fx * x_edge_m / 2.0;
    const int v = 120, u0 = 100, u1 = 220;
    double frac_box = 0;
    for (int u = u0; u <= u1; ++u)
      frac_box += (image.at<cv::Vec3b>(v, u)[1] - 51.0) / (204.0 - 51.0);
    const double measured = u0 - 0.5 + frac_box;
    // n² sub-columns: the coverage is a multiple of 1/16 (±1/32), 8-bit rounding adds < 0.004.
    EXPECT_NEAR(measured, u_edge, 1.0 / 32 + 0.005) << "edge at " << u_edge;
  }
}

TEST(Renderer, SphereSilhouetteAreaAndCentreMatchTheAnalyticEllipse) {
  // Off-axis sphere under a pinhole: the silhouette is an ellipse of area π a b whose centre lies
  // farther out than the projected centre (truth.hpp). Coverage summed over pixels gives both.
  const BrownCamera cam = pinhole();
  Scene scene = flat_scene();
  Sphere ball;
  ball.center_world = Eigen::Vector3d(0.22, -0.12, 1.0);  // whole silhouette inside the image
  ball.radius_m = 0.2;
  ball.material.albedo_rgb = Eigen::Vector3d(0.8, 0.8, 0.8);
  scene.spheres.push_back(ball);
  RenderOptions o;
  o.supersample = 4;
  const cv::Mat image = render_view(scene, cam, Eigen::Isometry3d::Identity(), o);
  const SphereView view = sphere_view(ball, cam, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(view.ellipse_axes_px && view.ellipse_center_px && view.center_px);
  const double analytic_area =
      std::numbers::pi * view.ellipse_axes_px->x() * view.ellipse_axes_px->y();
  double area = 0, su = 0, sv = 0;
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) {
      const double f = (image.at<cv::Vec3b>(v, u)[1] - 51.0) / (204.0 - 51.0);
      area += f;
      su += f * u;
      sv += f * v;
    }
  EXPECT_NEAR(area / analytic_area, 1.0, 0.003) << "area " << area << " vs " << analytic_area;
  const Eigen::Vector2d centroid(su / area, sv / area);
  const double offset = (*view.ellipse_center_px - *view.center_px).norm();
  EXPECT_GT(offset, 1.0) << "the test needs an off-axis sphere";
  EXPECT_LT((centroid - *view.ellipse_center_px).norm(), 0.05);
  EXPECT_GT((centroid - *view.center_px).norm(), 0.8 * offset);
}

TEST(Renderer, RoundedPlateAreaMatchesAnalytic) {
  // Frontal plate at depth Z: image area (f/Z)² (w h − (4 − π) r²).
  const BrownCamera cam = pinhole();
  Scene scene = flat_scene();
  Plate plate;
  plate.width_m = 0.09;
  plate.height_m = 0.094;
  plate.corner_radius_m = 0.012;
  plate.material.albedo_rgb = Eigen::Vector3d(0.8, 0.8, 0.8);
  // Plate frame: front face z = 0 with normal +z toward the camera at the origin → plate z =
  // −camera z.
  plate.T_world_plate.linear() =
      Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const double Z = 0.25;
  plate.T_world_plate.translation() = Eigen::Vector3d(-0.04, 0.05, Z);
  scene.plates.push_back(plate);
  RenderOptions o;
  o.supersample = 4;
  const cv::Mat image = render_view(scene, cam, Eigen::Isometry3d::Identity(), o);
  const double r = plate.corner_radius_m;
  const double analytic =
      std::pow(cam.fx / Z, 2) * (plate.width_m * plate.height_m - (4 - std::numbers::pi) * r * r);
  const double sharp = std::pow(cam.fx / Z, 2) * plate.width_m * plate.height_m;
  const double area = coverage_sum(image, 51.0, 204.0);
  EXPECT_NEAR(area / analytic, 1.0, 0.003)
      << area << " vs " << analytic << " (sharp corners: " << sharp << ")";
}

TEST(Renderer, StairRisersAndTreadsFollowLambert) {
  const StereoRig rig = humanoid_head_rig();
  const Eigen::Isometry3d T_world_left = humanoid_head_pose();
  const Scene scene = default_stair_scene();
  RenderOptions o;
  o.supersample = 2;
  const cv::Mat image = render_view(scene, rig.left, T_world_left, o);
  const Staircase& s = scene.stairs[0];
  const Eigen::Vector3d l = scene.lighting.direction_to_light_world.normalized();
  auto expected = [&](const Eigen::Vector3d& n_stair) {
    const Eigen::Vector3d n = s.T_world_stair.linear() * n_stair;
    return 255.0 * s.material.albedo_rgb.y() *
           (scene.lighting.ambient + scene.lighting.diffuse * std::max(0.0, n.dot(l)));
  };
  auto green_at = [&](const Eigen::Vector3d& p_stair) {
    const auto q = project_point(scene, rig.left, T_world_left, s.T_world_stair * p_stair);
    EXPECT_TRUE(q.visible());
    return static_cast<double>(image.at<cv::Vec3b>(static_cast<int>(std::lround(q.q_px->y())),
                                                   static_cast<int>(std::lround(q.q_px->x())))[1]);
  };
  for (int i = 0; i < s.steps; ++i) {
    const double riser = green_at(Eigen::Vector3d(i * s.tread_m, 0.05, (i + 0.5) * s.rise_m));
    const double tread = green_at(Eigen::Vector3d((i + 0.5) * s.tread_m, 0.05, (i + 1) * s.rise_m));
    EXPECT_NEAR(riser, expected(-Eigen::Vector3d::UnitX()), 1.0);
    EXPECT_NEAR(tread, expected(Eigen::Vector3d::UnitZ()), 1.0);
    EXPECT_GT(tread - riser, 40.0);
  }
}

TEST(Renderer, DeterministicForASeed) {
  const StereoRig rig = humanoid_head_rig();
  const Scene scene = default_stair_scene();
  RenderOptions o = default_render_options(7);
  o.roi = cv::Rect(200, 200, 120, 80);  // keeps the test fast
  const StereoImages a = render_stereo(scene, rig, humanoid_head_pose(), o);
  const StereoImages b = render_stereo(scene, rig, humanoid_head_pose(), o);
  EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_INF), 0.0);
  o.seed = 8;
  const StereoImages c = render_stereo(scene, rig, humanoid_head_pose(), o);
  EXPECT_GT(cv::norm(a.left, c.left, cv::NORM_L1), 0.0);
  // The right image of seed 7 uses seed 8: same noise field as the left image of seed 8 (only
  // meaningful as a check of the documented seeding: both are noisy, they differ from seed 7's
  // left).
  EXPECT_GT(cv::norm(a.left, a.right, cv::NORM_L1), 0.0);
}

TEST(Renderer, NoiseHasTheRequestedSigma) {
  Scene scene = flat_scene();
  scene.background_rgb = Eigen::Vector3d(0.5, 0.5, 0.5);
  RenderOptions o;
  o.supersample = 1;
  o.noise_sigma = 3.0;
  o.seed = 3;
  const cv::Mat image = render_view(scene, pinhole(), Eigen::Isometry3d::Identity(), o);
  cv::Scalar mean, stddev;
  cv::meanStdDev(image.reshape(1), mean, stddev);
  EXPECT_NEAR(mean[0], 127.5, 0.1);
  EXPECT_NEAR(stddev[0], std::sqrt(9.0 + 1.0 / 12), 0.05);  // Gaussian plus 8-bit rounding
}

TEST(Renderer, RoiRenderEqualsFullRenderInsideTheRoi) {
  const StereoRig rig = humanoid_head_rig();
  const Scene scene = default_stair_scene();
  RenderOptions o = default_render_options(11);
  o.blur_sigma_px = 1.2;
  const cv::Mat full = render_view(scene, rig.left, humanoid_head_pose(), o);
  for (const cv::Rect roi :
       {cv::Rect(230, 190, 150, 120), cv::Rect(0, 0, 64, 48), cv::Rect(600, 430, 40, 50)}) {
    o.roi = roi;
    const cv::Mat part = render_view(scene, rig.left, humanoid_head_pose(), o);
    EXPECT_EQ(cv::norm(part(roi), full(roi), cv::NORM_INF), 0.0) << roi;
    // outside: the background colour
    cv::Mat mask(full.size(), CV_8U, cv::Scalar(255));
    mask(roi).setTo(0);
    cv::Scalar bg(std::lround(255 * scene.background_rgb.z()),
                  std::lround(255 * scene.background_rgb.y()),
                  std::lround(255 * scene.background_rgb.x()));
    cv::Mat expected(full.size(), CV_8UC3, bg);
    EXPECT_EQ(cv::norm(part, expected, cv::NORM_INF, mask), 0.0);
  }
}

TEST(Renderer, RayTablesAreCachedAndRendersAreThreadSafe) {
  clear_ray_table_cache();
  const StereoRig rig = humanoid_head_rig();
  const Scene scene = default_stair_scene();
  RenderOptions o;
  o.supersample = 1;
  const cv::Mat reference = render_view(scene, rig.left, humanoid_head_pose(), o);
  EXPECT_EQ(ray_table_cache_entries(), 1u);
  render_view(scene, rig.left, humanoid_head_pose(), o);
  EXPECT_EQ(ray_table_cache_entries(), 1u);  // same camera: table reused
  BrownCamera other = rig.left;
  other.fx += 1e-9;  // any parameter change is a different table
  clear_ray_table_cache();
  cv::Mat a, b;
  std::thread t1([&] { a = render_view(scene, rig.left, humanoid_head_pose(), o); });
  std::thread t2([&] { b = render_view(scene, other, humanoid_head_pose(), o); });
  t1.join();
  t2.join();
  EXPECT_EQ(ray_table_cache_entries(), 2u);
  EXPECT_EQ(cv::norm(a, reference, cv::NORM_INF), 0.0);
  EXPECT_LE(cv::norm(b, reference, cv::NORM_INF), 2.0);
}

TEST(Renderer, CastRayReportsTheNearestSurface) {
  Scene scene;  // floor on
  Sphere ball;
  ball.center_world = Eigen::Vector3d(3, 0, 0.5);
  ball.radius_m = 0.5;
  scene.spheres.push_back(ball);
  const auto hit = cast_ray(scene, Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(1, 0, 0));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 2.5, 1e-12);
  EXPECT_NEAR((hit->normal_world - Eigen::Vector3d(-1, 0, 0)).norm(), 0, 1e-12);
  const auto floor = cast_ray(scene, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, -1));
  ASSERT_TRUE(floor);
  EXPECT_NEAR(floor->point_world.z(), 0, 1e-12);
  EXPECT_NEAR(floor->distance_m, std::sqrt(2.0), 1e-12);
  EXPECT_FALSE(cast_ray(scene, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 1)));
}

}  // namespace
}  // namespace stereoguide::sim
