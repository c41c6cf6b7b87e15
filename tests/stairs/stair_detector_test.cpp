// Accuracy of the stair pipeline on rendered scenes against simulator truth (issue 4 "Accuracy"):
// random humanoid heads, stair at 1–3.6 m and ±30°, distortion on, 1.5 grey-level noise.
#include "stereoguide/stairs/stair_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <random>
#include <thread>

#include "stairs/stair_scene_support.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/sim/scene_file.hpp"

namespace sg = stereoguide;
using sg::testing::HeadSample;

namespace {

struct PositiveCase {
  HeadSample head;
  sg::sim::Scene scene;
  sg::sim::StairMeasurementTruth truth;
  sg::stairs::StairObservation obs;
  sg::stairs::StairObservation obs_nms;  // same images, plain non-maximum suppression peaks
  // Stair edges (baseline, riser tops) in view: how many detected lines lie on each.
  std::vector<int> matches_enhanced, matches_nms;
};

// Distorted left-image segments of the stair's straight edges (baseline, then riser tops) with
// both ends in view and unoccluded.
std::vector<sg::stairs::LineSegmentPx> true_stair_edges_px(const sg::sim::Scene& scene,
                                                           const HeadSample& h) {
  const auto kp = sg::sim::stair_key_points(scene.stairs[0]);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> edges{
      {kp.baseline_left_world, kp.baseline_right_world}};
  for (const auto& e : kp.riser_top_edges_world) edges.push_back(e);
  std::vector<sg::stairs::LineSegmentPx> out;
  for (const auto& [a, b] : edges) {
    const auto pa = sg::sim::project_point(scene, h.rig.left, h.T_world_left, a, 1e-3);
    const auto pb = sg::sim::project_point(scene, h.rig.left, h.T_world_left, b, 1e-3);
    if (pa.q_px && pb.q_px && h.rig.left.contains(*pa.q_px, 5) && h.rig.left.contains(*pb.q_px, 5))
      out.push_back({*pa.q_px, *pb.q_px});
  }
  return out;
}

// A detected segment lies on a true edge: directions within 2°, the true edge's midpoint within
// 1.5 px of the detected line and inside its extent.
bool on_edge(const sg::stairs::LineSegmentPx& det, const sg::stairs::LineSegmentPx& truth) {
  const Eigen::Vector2d d = (det.b - det.a).normalized(), t = (truth.b - truth.a).normalized();
  if (std::abs(d.x() * t.y() - d.y() * t.x()) > std::sin(2.0 * M_PI / 180)) return false;
  const Eigen::Vector2d m = 0.5 * (truth.a + truth.b) - det.a;
  const double along = m.dot(d);
  return std::abs(m.x() * d.y() - m.y() * d.x()) < 1.5 && along > 0 &&
         along < (det.b - det.a).norm();
}

std::vector<int> count_matches(const sg::stairs::StairObservation& o,
                               const std::vector<sg::stairs::LineSegmentPx>& truth) {
  std::vector<sg::stairs::LineSegmentPx> det = o.family_lines_px;
  if (o.baseline_px) det.push_back(*o.baseline_px);
  std::vector<int> n(truth.size(), 0);
  for (std::size_t k = 0; k < truth.size(); ++k)
    for (const auto& l : det) n[k] += on_edge(l, truth[k]);
  return n;
}

// Scene i: lens i mod kLenses, height/pitch/baseline, distance 1–3.6 m and yaw ±30° drawn from
// (seed, i); redrawn until both baseline ends are visible in the left image (a stair whose baseline
// is out of view is the partial case, tested separately).
PositiveCase make_positive(std::uint64_t i) {
  for (std::uint64_t attempt = 0;; ++attempt) {
    PositiveCase c;
    c.head = sg::testing::random_head_for_lens(7000 + 31 * i + attempt, static_cast<int>(i));
    std::mt19937_64 rng(9000 + 31 * i + attempt);
    const double dist = std::uniform_real_distribution<double>(1.0, 3.6)(rng);
    const double yaw = std::uniform_real_distribution<double>(-30, 30)(rng);
    c.scene = sg::sim::default_stair_scene(dist, yaw, 3);
    const auto kp = sg::sim::stair_key_points(c.scene.stairs[0]);
    bool visible = true;
    for (const auto& p : {kp.baseline_left_world, kp.baseline_right_world}) {
      const auto pp =
          sg::sim::project_point(c.scene, c.head.rig.left, c.head.T_world_left, p, 1e-3);
      visible = visible && pp.q_px && c.head.rig.left.contains(*pp.q_px, 10);
    }
    if (!visible && attempt < 20) continue;
    c.truth =
        sg::sim::stair_measurement_truth(c.scene.stairs[0], c.head.rig.left, c.head.T_world_left);
    const auto img = sg::testing::render(c.scene, c.head, 100 + i);
    c.obs = sg::stairs::detect_stairs(c.head.rig, img.left, img.right);
    sg::stairs::StairOptions nms;
    nms.peak_detector = sg::stairs::PeakDetector::nms;
    c.obs_nms = sg::stairs::detect_stairs(c.head.rig, img.left, img.right, nms);
    const auto edges = true_stair_edges_px(c.scene, c.head);
    c.matches_enhanced = count_matches(c.obs, edges);
    c.matches_nms = count_matches(c.obs_nms, edges);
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

// Issue 4 "Accuracy": 24 rendered positives over the full head and stair ranges; detection on
// ≥ 95 % (at most one miss), distance ≤ 0.5 %, yaw ≤ 0.5°, step height ≤ 5 mm, end points ≤ 1 %
// of their range. Also the METHODS A4 comparison on the same images: plain NMS peaks, and how
// often a stair edge is missed or doubled by each detector.
TEST(StairDetector, AccuracyOnRandomHumanoidHeads) {
  const int n = 24;
  const auto cases =
      parallel_map(n, [](int i) { return make_positive(static_cast<std::uint64_t>(i)); });
  int found = 0;
  double z2[3] = {0, 0, 0};  // Σ (error / 1σ)² for distance, yaw, step height
  double max_dist_rel = 0, max_yaw = 0, max_h = 0, max_ep_rel = 0, min_d = 1e9, max_d = 0,
         min_yaw = 1e9, max_yaw_t = -1e9;
  for (int i = 0; i < n; ++i) {
    const auto& c = cases[i];
    const auto& o = c.obs;
    min_d = std::min(min_d, c.truth.distance_m);
    max_d = std::max(max_d, c.truth.distance_m);
    min_yaw = std::min(min_yaw, c.truth.yaw_deg);
    max_yaw_t = std::max(max_yaw_t, c.truth.yaw_deg);
    std::printf(
        "scene %2d: f %.0f truth d %.3f yaw %6.2f | found %d %s | d %.4f yaw %7.3f h %.4f | tri %s "
        "| %.1f ms\n",
        i, c.head.rig.left.fx, c.truth.distance_m, c.truth.yaw_deg, o.found, o.reason.c_str(),
        o.combined.distance_m, o.combined.yaw_deg, o.combined.step_height_m.value_or(-1),
        o.triangulation ? "yes" : "no", o.timing.total_ms);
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
    EXPECT_FALSE(o.partial) << "scene " << i;
    // The reported 1σ is a real number and small.
    EXPECT_GT(o.uncertainty.distance_m, 0);
    EXPECT_LT(o.uncertainty.distance_m, 0.05);
    ASSERT_TRUE(o.uncertainty.step_height_m) << "scene " << i;
    z2[0] += std::pow((o.combined.distance_m - c.truth.distance_m) / o.uncertainty.distance_m, 2);
    z2[1] += std::pow((o.combined.yaw_deg - c.truth.yaw_deg) / o.uncertainty.yaw_deg, 2);
    z2[2] += std::pow(
        (*o.combined.step_height_m - c.truth.step_height_m) / *o.uncertainty.step_height_m, 2);
  }
  // The 1σ means what it says: errors divided by it have an RMS near 1 (0.25–2 allows for 23
  // samples and for the model's approximations; the height's was 5.5 while it ignored the
  // baseline and the riser top's systematic part).
  const char* z_names[3] = {"distance", "yaw", "step height"};
  for (int k = 0; k < 3; ++k) {
    const double z_rms = std::sqrt(z2[k] / std::max(found, 1));
    std::printf("%s: RMS of error / reported 1 sigma = %.2f\n", z_names[k], z_rms);
    EXPECT_GT(z_rms, 0.25) << z_names[k];
    EXPECT_LT(z_rms, 2.0) << z_names[k];
  }
  // Plain NMS peaks on the same images (METHODS A4 comparison): detections, worst errors, and
  // missed / doubled stair edges for both detectors.
  int found_nms = 0, edges = 0, missed_enh = 0, doubled_enh = 0, missed_nms = 0, doubled_nms = 0;
  double max_d_nms = 0, max_h_nms = 0;
  for (const auto& c : cases) {
    for (std::size_t k = 0; k < c.matches_enhanced.size(); ++k) {
      ++edges;
      missed_enh += c.matches_enhanced[k] == 0;
      doubled_enh += c.matches_enhanced[k] > 1;
      missed_nms += c.matches_nms[k] == 0;
      doubled_nms += c.matches_nms[k] > 1;
    }
    if (!c.obs_nms.found) continue;
    ++found_nms;
    max_d_nms = std::max(max_d_nms, std::abs(c.obs_nms.combined.distance_m - c.truth.distance_m) /
                                        c.truth.distance_m);
    if (c.obs_nms.combined.step_height_m)
      max_h_nms =
          std::max(max_h_nms, std::abs(*c.obs_nms.combined.step_height_m - c.truth.step_height_m));
  }
  std::printf("ranges covered: distance %.2f–%.2f m, yaw %.1f–%.1f deg\n", min_d, max_d, min_yaw,
              max_yaw_t);
  std::printf(
      "stair edges in view: %d | enhanced: missed %d, doubled %d | NMS: missed %d, doubled %d\n",
      edges, missed_enh, doubled_enh, missed_nms, doubled_nms);
  std::printf("NMS peaks: found %d/%d; max |distance err| %.3f %%, max |step err| %.1f mm\n",
              found_nms, n, 100 * max_d_nms, 1000 * max_h_nms);
  std::printf(
      "found %d/%d; max |distance err| %.3f %%, max |yaw err| %.3f deg, max |step err| %.1f mm, "
      "max endpoint %.2f %%\n",
      found, n, 100 * max_dist_rel, max_yaw, 1000 * max_h, 100 * max_ep_rel);
  EXPECT_GE(found, n - 1);  // ≥ 95 % of positives: with 24 scenes, at most one miss
  // The scenes span the ranges (so the test cannot pass on an easy subset).
  EXPECT_LT(min_d, 1.5);
  EXPECT_GT(max_d, 3.0);
  EXPECT_LT(min_yaw, -15);
  EXPECT_GT(max_yaw_t, 15);
  // The enhanced detector misses or doubles at most one in ten stair edges in view.
  EXPECT_GT(edges, 2 * n);
  EXPECT_LE(10 * (missed_enh + doubled_enh), edges);
}

// Issue 4: zero false stairs on 20 negative scenes — red and blue boxes, balls, textured clutter,
// empty floors, a green mat lying on the floor, random non-green boxes — and two harder ones of
// the stair's own colour: a green ball and a green pillar.
TEST(StairDetector, NegativeScenesGiveNoStair) {
  auto box = [](double x, double y, double sx, double sy, double sz, Eigen::Vector3d rgb,
                sg::sim::Texture tex, double yaw_rad) {
    sg::sim::Box b;
    b.T_world_box =
        Eigen::Translation3d(x, y, sz / 2) * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
    b.size_m = {sx, sy, sz};
    b.material.albedo_rgb = rgb;
    b.material.texture = tex;
    b.material.texture_contrast = 0.5;
    b.material.texture_scale_m = 0.03;
    return b;
  };
  // A colour of hue in [200°, 400°) (blue, purple, magenta, red, orange): never the stair's green.
  auto non_green = [](std::mt19937_64& rng) {
    const double h = std::fmod(std::uniform_real_distribution<double>(200, 400)(rng), 360.0) / 60.0;
    const double s = std::uniform_real_distribution<double>(0.5, 0.9)(rng),
                 v = std::uniform_real_distribution<double>(0.3, 0.8)(rng);
    const double c = v * s, x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), m = v - c;
    Eigen::Vector3d rgb;
    if (h < 1)
      rgb = {c, x, 0};
    else if (h < 2)
      rgb = {x, c, 0};
    else if (h < 3)
      rgb = {0, c, x};
    else if (h < 4)
      rgb = {0, x, c};
    else if (h < 5)
      rgb = {x, 0, c};
    else
      rgb = {c, 0, x};
    return Eigen::Vector3d(rgb + Eigen::Vector3d::Constant(m));
  };
  const int n = 22;
  const auto results = parallel_map(n, [&](int i) {
    auto s = sg::sim::default_stair_scene(2.0, 0.0, 3);
    s.stairs.clear();
    s.spheres.clear();
    std::mt19937_64 rng(4200 + i);
    auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    using sg::sim::Texture;
    if (i < 4) {  // red boxes
      s.boxes.push_back(box(U(1.4, 3.0), U(-0.4, 0.4), U(0.3, 0.6), U(0.4, 0.9), U(0.08, 0.3),
                            {0.75, 0.1, 0.08}, Texture::solid, U(-0.5, 0.5)));
    } else if (i < 8) {  // blue boxes
      s.boxes.push_back(box(U(1.4, 3.0), U(-0.4, 0.4), U(0.3, 0.6), U(0.4, 0.9), U(0.08, 0.3),
                            {0.1, 0.15, 0.7}, Texture::solid, U(-0.5, 0.5)));
    } else if (i < 11) {  // a ball (red as in paper A, then blue, then orange)
      const Eigen::Vector3d colours[3] = {{0.8, 0.08, 0.06}, {0.1, 0.2, 0.75}, {0.85, 0.4, 0.05}};
      const double r = U(0.08, 0.15);
      s.spheres.push_back(sg::sim::Sphere{
          {U(1.4, 2.8), U(-0.3, 0.3), r}, r, {colours[i - 8], Texture::solid, 0.05, 0.0}});
    } else if (i < 15) {  // textured clutter
      for (int k = 0; k < 5; ++k)
        s.boxes.push_back(box(U(1.4, 3.2), U(-0.8, 0.8), U(0.15, 0.35), U(0.15, 0.35),
                              U(0.08, 0.35), non_green(rng),
                              k % 2 ? Texture::checker : Texture::noise, U(0, 3)));
    } else if (i < 17) {   // empty floor
    } else if (i == 17) {  // a green mat lying on the floor (flat: the floor constraint rejects it)
      s.boxes.push_back(box(2.0, 0.0, 0.5, 0.8, 0.002, {0.15, 0.65, 0.2}, Texture::solid, 0.1));
    } else if (i < 20) {  // random non-green boxes, solid and textured
      for (int k = 0; k < 8; ++k)
        s.boxes.push_back(box(U(1.2, 3.5), U(-1.0, 1.0), U(0.1, 0.5), U(0.1, 0.5), U(0.05, 0.4),
                              non_green(rng), k % 3 == 0 ? Texture::solid : Texture::noise,
                              U(0, 3)));
    } else if (i ==
               20) {  // harder: a ball of the stair's own green (off the floor, no straight edges)
      s.spheres.push_back(
          sg::sim::Sphere{{2.0, 0.1, 0.15}, 0.15, {{0.15, 0.65, 0.2}, Texture::solid, 0.05, 0.0}});
    } else {  // harder: a green pillar, far taller than a step
      s.boxes.push_back(box(2.2, 0.1, 0.3, 0.4, 0.9, {0.15, 0.65, 0.2}, Texture::solid, 0.2));
    }
    const auto head = sg::testing::random_head_for_lens(500 + i, i);
    const auto img = sg::testing::render(s, head, 900 + i);
    return sg::stairs::detect_stairs(head.rig, img.left, img.right);
  });
  for (int i = 0; i < n; ++i) {
    std::printf("negative %2d: found %d (%s)\n", i, results[i].found, results[i].reason.c_str());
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
  const auto truth =
      sg::sim::stair_measurement_truth(scene.stairs[0], head.rig.left, head.T_world_left);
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
  const Eigen::Vector3d foot_world(T_world_left.translation().x(), T_world_left.translation().y(),
                                   0);
  const Eigen::Vector3d nrm(std::cos(yaw), std::sin(yaw), 0),
      along(-std::sin(yaw), std::cos(yaw), 0);
  const Eigen::Vector3d a = T_left_world * (foot_world + d * nrm - 0.3 * along);
  const Eigen::Vector3d b = T_left_world * (foot_world + d * nrm + 0.4 * along);
  const auto m = sg::stairs::measure_floor_line(g, b, a);
  EXPECT_NEAR(m.distance_m, d, 1e-9);
  EXPECT_NEAR(m.yaw_deg, 20.0, 1e-7);
}

// Two stairs the detector once missed, from scenes with random rigs and poses outside this file's
// generator (tests/data/stairs/*.yaml): at 2.8 m turned 30°, its edges converge by ~4° and greedy
// line families split the baseline from its riser tops; at 3 m with a 7.3 cm baseline, its
// outline moves ~1 px against the floor homography, and the difference image, its photometric gain
// then estimated from the spread of a region mostly of flat paint, missed it.
TEST(StairDetector, FarStairsThatOnceFailed) {
  const std::filesystem::path dir = std::filesystem::path(SG_TEST_DATA_DIR) / "stairs";
  for (const char* name : {"far_steep_yaw.yaml", "far_short_baseline.yaml"}) {
    const auto rendered = sg::sim::render_scene_file(sg::sim::read_scene_file(dir / name));
    const auto o =
        sg::stairs::detect_stairs(rendered.rig, rendered.images.left, rendered.images.right);
    ASSERT_TRUE(o.found) << name << ": " << o.reason;
    const auto& t = rendered.truth["stairs"][0]["measurement"];
    EXPECT_NEAR(o.combined.distance_m, t["distance_m"].get<double>(),
                0.002 * t["distance_m"].get<double>())
        << name;
    EXPECT_NEAR(o.combined.yaw_deg, t["yaw_deg"].get<double>(), 0.1) << name;
    ASSERT_TRUE(o.combined.step_height_m) << name;
    EXPECT_NEAR(*o.combined.step_height_m, t["step_height_m"].get<double>(), 0.002) << name;
  }
}

// Paint is no stair: a green mat with a darker green stripe across it, flat on the floor, has a
// "riser top" with the colour on both sides, so only the floor-plane check can reject it — at
// 2.2 m with each lens, and at 3.4 m seen with a 6 cm baseline. (Before the photometric gain came
// from pixel ratios, the flat mat filling the region made the floor around it look off-plane.)
TEST(StairDetector, StripedMatOnTheFloorIsNoStair) {
  auto flat_box = [](double x, double size_x, double z, Eigen::Vector3d rgb) {
    sg::sim::Box b;
    b.T_world_box =
        Eigen::Translation3d(x, 0.0, z / 2) * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ());
    b.size_m = {size_x, 0.8, z};
    b.material.albedo_rgb = rgb;
    b.material.texture = sg::sim::Texture::solid;
    return b;
  };
  for (int i = 0; i < 6; ++i) {
    const double x = i < 4 ? 2.2 : 3.4;
    auto s = sg::sim::default_stair_scene(2.0, 0.0, 3);
    s.stairs.clear();
    s.spheres.clear();
    s.boxes.push_back(flat_box(x, 0.6, 0.002, {0.15, 0.65, 0.2}));
    s.boxes.push_back(flat_box(x - 0.1, 0.08, 0.003, {0.08, 0.35, 0.1}));  // the stripe, 8 cm wide
    auto head = sg::testing::random_head_for_lens(600 + i, i);
    if (i >= 4)
      head.rig.T_right_left.translation() *= 0.06 / head.rig.T_right_left.translation().norm();
    const auto img = sg::testing::render(s, head, 700 + i);
    const auto o = sg::stairs::detect_stairs(head.rig, img.left, img.right);
    std::printf("striped mat %d at %.1f m: found %d (%s)\n", i, x, o.found, o.reason.c_str());
    EXPECT_FALSE(o.found) << "head " << i;
    EXPECT_EQ(o.reason, "the colour region lies on the floor plane") << "head " << i;
  }
}
