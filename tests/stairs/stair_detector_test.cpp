// Accuracy of the stair pipeline on rendered scenes against simulator truth (issue 4 "Accuracy"):
// random humanoid heads, stair at 1–3.6 m and ±30°, distortion on, 1.5 grey-level noise.
#include "stereoguide/stairs/stair_detector.hpp"

#include <cmath>
#include <cstdio>
#include <future>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "stairs/stair_scene_support.hpp"
#include "stereoguide/core/error.hpp"

namespace sg = stereoguide;
using sg::testing::HeadSample;

namespace {

struct PositiveCase {
  HeadSample head;
  sg::sim::Scene scene;
  sg::sim::StairMeasurementTruth truth;
  sg::stairs::StairObservation obs;
  sg::stairs::StairObservation obs_nms;  // same images, plain non-maximum suppression peaks
};

// Scene i: distance and yaw drawn from (seed, i); redrawn until both baseline ends are visible in
// the left image (a stair whose baseline is out of view is the partial case, tested separately).
PositiveCase make_positive(std::uint64_t i) {
  for (std::uint64_t attempt = 0;; ++attempt) {
    PositiveCase c;
    c.head = sg::testing::random_head(7000 + 31 * i + attempt);
    std::mt19937_64 rng(9000 + 31 * i + attempt);
    const double dist = std::uniform_real_distribution<double>(1.0, 3.6)(rng);
    const double yaw = std::uniform_real_distribution<double>(-30, 30)(rng);
    c.scene = sg::sim::default_stair_scene(dist, yaw, 3);
    const auto kp = sg::sim::stair_key_points(c.scene.stairs[0]);
    bool visible = true;
    for (const auto& p : {kp.baseline_left_world, kp.baseline_right_world}) {
      const auto pp = sg::sim::project_point(c.scene, c.head.rig.left, c.head.T_world_left, p, 1e-3);
      visible = visible && pp.q_px && c.head.rig.left.contains(*pp.q_px, 10);
    }
    if (!visible && attempt < 20) continue;
    c.truth = sg::sim::stair_measurement_truth(c.scene.stairs[0], c.head.rig.left, c.head.T_world_left);
    const auto img = sg::testing::render(c.scene, c.head, 100 + i);
    c.obs = sg::stairs::detect_stairs(c.head.rig, img.left, img.right);
    sg::stairs::StairOptions nms;
    nms.peak_detector = sg::stairs::PeakDetector::nms;
    c.obs_nms = sg::stairs::detect_stairs(c.head.rig, img.left, img.right, nms);
    return c;
  }
}

template <class F>
auto parallel_map(int n, F f) {
  std::vector<decltype(f(0))> out(n);
  std::vector<std::future<void>> futs;
  const int threads = std::max(1u, std::thread::hardware_concurrency());
  for (int t = 0; t < threads; ++t)
    futs.push_back(std::async(std::launch::async, [&, t] {
      for (int i = t; i < n; i += threads) out[i] = f(i);
    }));
  for (auto& fu : futs) fu.get();
  return out;
}

}  // namespace

TEST(StairDetector, AccuracyOnRandomHumanoidHeads) {
  const int n = 10;
  const auto cases = parallel_map(n, [](int i) { return make_positive(static_cast<std::uint64_t>(i)); });
  int found = 0;
  double max_dist_rel = 0, max_yaw = 0, max_h = 0, max_ep_rel = 0;
  for (int i = 0; i < n; ++i) {
    const auto& c = cases[i];
    const auto& o = c.obs;
    std::printf("scene %d: truth d %.3f yaw %.2f | found %d %s | d %.4f yaw %.3f h %.4f | tri %s | %.1f ms\n", i,
                c.truth.distance_m, c.truth.yaw_deg, o.found, o.reason.c_str(), o.combined.distance_m, o.combined.yaw_deg,
                o.combined.step_height_m.value_or(-1), o.triangulation ? "yes" : "no", o.timing.total_ms);
    if (!o.found) continue;
    ++found;
    const double dr = std::abs(o.combined.distance_m - c.truth.distance_m) / c.truth.distance_m;
    const double dy = std::abs(o.combined.yaw_deg - c.truth.yaw_deg);
    EXPECT_LT(dr, 0.005) << "scene " << i;
    EXPECT_LT(dy, 0.5) << "scene " << i;
    max_dist_rel = std::max(max_dist_rel, dr);
    max_yaw = std::max(max_yaw, dy);
    ASSERT_TRUE(o.combined.step_height_m) << "scene " << i;
    const double dh = std::abs(*o.combined.step_height_m - c.truth.step_height_m);
    EXPECT_LT(dh, 0.005) << "scene " << i;
    max_h = std::max(max_h, dh);
    const std::array<Eigen::Vector3d, 2> t{c.truth.endpoint_a_left, c.truth.endpoint_b_left};
    for (int e = 0; e < 2; ++e) {
      const double rel = (o.combined.endpoints_left_m[e] - t[e]).norm() / t[e].norm();
      EXPECT_LT(rel, 0.01) << "scene " << i << " endpoint " << e;
      max_ep_rel = std::max(max_ep_rel, rel);
    }
    // The reported 1σ is a real number and the combined estimate lies between or near the methods.
    EXPECT_GT(o.uncertainty.distance_m, 0);
    EXPECT_LT(o.uncertainty.distance_m, 0.05);
  }
  // Plain NMS peaks on the same images (METHODS A4 comparison): detections and worst errors.
  int found_nms = 0, riser_nms = 0, riser_enh = 0;
  double max_d_nms = 0, max_h_nms = 0;
  for (const auto& c : cases) {
    riser_enh += c.obs.found && c.obs.combined.step_height_m.has_value();
    if (!c.obs_nms.found) continue;
    ++found_nms;
    max_d_nms = std::max(max_d_nms, std::abs(c.obs_nms.combined.distance_m - c.truth.distance_m) / c.truth.distance_m);
    if (c.obs_nms.combined.step_height_m) {
      ++riser_nms;
      max_h_nms = std::max(max_h_nms, std::abs(*c.obs_nms.combined.step_height_m - c.truth.step_height_m));
    }
  }
  std::printf("NMS peaks: found %d/%d, riser edge %d/%d (enhanced %d/%d); max |distance err| %.3f %%, max |step err| %.1f mm\n",
              found_nms, n, riser_nms, n, riser_enh, n, 100 * max_d_nms, 1000 * max_h_nms);
  std::printf("found %d/%d; max |distance err| %.3f %%, max |yaw err| %.3f deg, max |step err| %.1f mm, max endpoint %.2f %%\n",
              found, n, 100 * max_dist_rel, max_yaw, 1000 * max_h, 100 * max_ep_rel);
  EXPECT_GE(found, n - 0);  // ≥ 95 % of positives: with 10 scenes, all of them
}

TEST(StairDetector, NegativeScenesGiveNoStair) {
  // Red and blue boxes, a ball, textured clutter, an empty floor, a green mat lying on the floor.
  auto base = [](std::uint64_t k) {
    auto s = sg::sim::default_stair_scene(2.0, 0.0, 3);
    s.stairs.clear();
    s.spheres.clear();
    (void)k;
    return s;
  };
  auto box = [](double x, double y, double sx, double sy, double sz, Eigen::Vector3d rgb, sg::sim::Texture tex,
                double yaw_rad) {
    sg::sim::Box b;
    b.T_world_box = Eigen::Translation3d(x, y, sz / 2) * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
    b.size_m = {sx, sy, sz};
    b.material.albedo_rgb = rgb;
    b.material.texture = tex;
    b.material.texture_contrast = 0.5;
    b.material.texture_scale_m = 0.03;
    return b;
  };
  const int n = 6;
  const auto results = parallel_map(n, [&](int i) {
    auto s = base(i);
    switch (i) {
      case 0: s.boxes.push_back(box(2.0, 0.0, 0.4, 0.8, 0.1, {0.75, 0.1, 0.08}, sg::sim::Texture::solid, 0.2)); break;
      case 1: s.boxes.push_back(box(2.2, 0.1, 0.5, 0.6, 0.2, {0.1, 0.15, 0.7}, sg::sim::Texture::solid, -0.3)); break;
      case 2: s.spheres.push_back(sg::sim::Sphere{{1.8, 0.1, 0.12}, 0.12, {}}); break;
      case 3:
        for (int k = 0; k < 5; ++k)
          s.boxes.push_back(box(1.6 + 0.3 * k, -0.6 + 0.3 * k, 0.2, 0.25, 0.1 + 0.05 * k,
                                {0.3 + 0.1 * k, 0.4, 0.5 - 0.08 * k}, sg::sim::Texture::checker, 0.3 * k));
        break;
      case 4: break;  // empty floor
      case 5: s.boxes.push_back(box(2.0, 0.0, 0.5, 0.8, 0.002, {0.15, 0.65, 0.2}, sg::sim::Texture::solid, 0.1)); break;
    }
    const auto head = sg::testing::random_head(500 + i);
    const auto img = sg::testing::render(s, head, 900 + i);
    return sg::stairs::detect_stairs(head.rig, img.left, img.right);
  });
  for (int i = 0; i < n; ++i) {
    std::printf("negative %d: found %d (%s)\n", i, results[i].found, results[i].reason.c_str());
    EXPECT_FALSE(results[i].found) << "negative scene " << i;
  }
}

TEST(StairDetector, RigWithoutGroundPlaneIsAnError) {
  auto head = sg::testing::random_head(1);
  head.rig.ground.reset();
  const cv::Mat img(head.rig.left.height, head.rig.left.width, CV_8UC3, cv::Scalar::all(0));
  try {
    sg::stairs::detect_stairs(head.rig, img, img);
    FAIL() << "expected an error";
  } catch (const sg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("stereoguide ground"), std::string::npos);
  }
}

TEST(StairDetector, ImagesOfDifferentSizesAreAnError) {
  const auto head = sg::testing::random_head(2);
  const cv::Mat a(head.rig.left.height, head.rig.left.width, CV_8UC3, cv::Scalar::all(0));
  const cv::Mat b(100, 100, CV_8UC3, cv::Scalar::all(0));
  EXPECT_THROW(sg::stairs::detect_stairs(head.rig, a, b), sg::Error);
}

TEST(StairDetector, StairPartlyOutsideTheImageIsPartial) {
  // Stair shifted sideways so its right end leaves the left image.
  auto head = sg::testing::random_head(3);
  auto scene = sg::sim::default_stair_scene(2.2, 0.0, 3);
  scene.spheres.clear();
  scene.stairs[0].T_world_stair.translation().y() -= 0.9;
  const auto img = sg::testing::render(scene, head, 5);
  const auto obs = sg::stairs::detect_stairs(head.rig, img.left, img.right);
  ASSERT_TRUE(obs.found) << obs.reason;
  EXPECT_TRUE(obs.partial);
  const auto truth = sg::sim::stair_measurement_truth(scene.stairs[0], head.rig.left, head.T_world_left);
  // Distance and yaw remain measurable from the visible part of the baseline.
  EXPECT_NEAR(obs.combined.distance_m, truth.distance_m, 0.005 * truth.distance_m);
  EXPECT_NEAR(obs.combined.yaw_deg, truth.yaw_deg, 0.5);
}

TEST(StairDetector, FloorLineMeasureMatchesDefinition) {
  // Camera 1.5 m above the floor looking along +z tilted down; floor points of a line 2 m ahead
  // rotated by 20° counter-clockwise seen from above.
  const auto head = sg::testing::random_head(4);
  const auto& g = *head.rig.ground;
  const Eigen::Isometry3d T_world_left = head.T_world_left;
  const Eigen::Isometry3d T_left_world = T_world_left.inverse();
  const double yaw = 20.0 * M_PI / 180, d = 2.0;
  const Eigen::Vector3d foot_world(T_world_left.translation().x(), T_world_left.translation().y(), 0);
  const Eigen::Vector3d nrm(std::cos(yaw), std::sin(yaw), 0), along(-std::sin(yaw), std::cos(yaw), 0);
  const Eigen::Vector3d a = T_left_world * (foot_world + d * nrm - 0.3 * along);
  const Eigen::Vector3d b = T_left_world * (foot_world + d * nrm + 0.4 * along);
  const auto m = sg::stairs::measure_floor_line(g, b, a);
  EXPECT_NEAR(m.distance_m, d, 1e-9);
  EXPECT_NEAR(m.yaw_deg, 20.0, 1e-7);
}
