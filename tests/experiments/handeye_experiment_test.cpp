// Paper B's experiment against simulator truth (issue 7 targets, modest trial counts).
#include "stereoguide/experiments/handeye_experiment.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "stereoguide/core/error.hpp"

using namespace stereoguide;
using namespace stereoguide::experiments;

namespace {
HandeyeExperimentConfig small(CornerMode corners, double focal, HeadMode mode, int trials) {
  HandeyeExperimentConfig c;
  c.trials = trials;
  c.seed = 7;
  c.focal_mm = {focal};
  c.modes = {mode};
  c.corners = corners;
  return c;
}
}  // namespace

TEST(HandeyeExperiment, AnalyticCornersAt45mmMeetTheTargets) {
  for (HeadMode mode : {HeadMode::static_cameras, HeadMode::fixating}) {
    const auto r = run_handeye_experiment(small(CornerMode::analytic, 45, mode, 12));
    ASSERT_EQ(r.settings.size(), 1u);
    const SettingResult& s = r.settings[0];
    EXPECT_EQ(s.converged, s.trials) << to_string(mode);
    for (int i = 0; i < 3; ++i) {
      const AxisStats& a = s.axes[i];
      EXPECT_LE(std::abs(a.mean_mm), 0.3) << "axis " << i;
      EXPECT_LE(std::max(a.max_pos_mm, -a.max_neg_mm), 1.0) << "axis " << i;
      EXPECT_LE(std::max(a.max_pos_mm, -a.max_neg_mm), a.expected_max_mm) << "axis " << i;
    }
  }
}

// Corners found in rendered images (ray-cast ROI patches, plate-corner tracker). Every trial must
// converge; the per-axis errors stay within the one-pixel bound; the tracking error against the
// true front-face corners is dominated by the 1 mm plate edge seen obliquely (docs/handeye.md).
TEST(HandeyeExperiment, RenderedCornersConvergeWithinTheOnePixelBound) {
  auto c = small(CornerMode::rendered, 45, HeadMode::static_cameras, 4);
  c.threads = 2;
  c.servo.after_zoom =
      handeye::AfterZoom::reprobe;  // the setting the decomposition was measured in
  const auto r = run_handeye_experiment(c);
  const SettingResult& s = r.settings[0];
  EXPECT_EQ(s.converged, s.trials);
  for (int i = 0; i < 3; ++i)
    EXPECT_LE(std::max(s.axes[i].max_pos_mm, -s.axes[i].max_neg_mm), s.axes[i].expected_max_mm)
        << "axis " << i;
  EXPECT_LE(std::max(s.axes[2].max_pos_mm, -s.axes[2].max_neg_mm), 1.0);
  EXPECT_GT(s.tracking_rms_px, 0.0);
  EXPECT_LT(s.tracking_rms_px, 0.35);
  // Error decomposition: the final move's execution error is the arm's repeatability (√2 · 20 µm
  // per axis: the previous move's error and its own), and the modelled side-face part explains
  // most of the depth error
  // (docs/results/handeye.md: 0.24 of 0.27 mm std at 45 mm, 50 trials).
  double z2 = 0, rest2 = 0;
  for (const TrialOutcome& o : s.outcomes) {
    ASSERT_TRUE(o.side_face_error_mm.has_value());
    EXPECT_LT((o.error_mm - o.visual_error_mm).cwiseAbs().maxCoeff(), 0.1);
    z2 += o.error_mm.z() * o.error_mm.z();
    rest2 += std::pow(o.error_mm.z() - o.side_face_error_mm->z(), 2);
  }
  EXPECT_LT(rest2, 0.5 * z2);
}

// Paper B: "as long as the corner can be consistently localized" the accuracy improves with focal
// length. Analytic corners are such corners (the true front-face corners plus 0.05 px noise): the
// depth and lateral spread shrink from 25 to 45 mm (100 trials, seeds 1–5 and 7: Z ratio
// 0.48–0.72, X 0.73–0.80). Y is left out: its spread is held up by the final move's removal of the
// 20 mm vertical offset, a floor fixed in millimetres (docs/results/handeye.md). With rendered 1 mm
// plates Z is floored by the side faces instead — the part this test cannot see.
TEST(HandeyeExperiment, ConsistentlyLocalisedCornersGetMoreAccurateWithFocalLength) {
  auto c = small(CornerMode::analytic, 25, HeadMode::static_cameras, 100);
  c.focal_mm = {25, 45};
  const auto r = run_handeye_experiment(c);
  ASSERT_EQ(r.settings.size(), 2u);
  const SettingResult& s25 = r.settings[0];
  const SettingResult& s45 = r.settings[1];
  ASSERT_EQ(s25.converged, 100);
  ASSERT_EQ(s45.converged, 100);
  EXPECT_LT(s45.axes[2].std_mm, 0.85 * s25.axes[2].std_mm);
  EXPECT_LT(s45.axes[0].std_mm, 0.9 * s25.axes[0].std_mm);
}

TEST(HandeyeExperiment, VisualErrorIsTheErrorWithoutTheArmsExecution) {
  auto c = small(CornerMode::analytic, 35, HeadMode::static_cameras, 4);
  c.arm_repeatability_m = 0;
  const auto r = run_handeye_experiment(c);
  for (const TrialOutcome& o : r.settings[0].outcomes) {
    ASSERT_EQ(o.status, handeye::ServoStatus::converged);
    EXPECT_LT((o.error_mm - o.visual_error_mm).norm(), 1e-6);
    EXPECT_FALSE(o.side_face_error_mm.has_value());  // analytic corners have no side faces
  }
}

TEST(HandeyeExperiment, ResultsDoNotDependOnThreadCount) {
  auto c = small(CornerMode::analytic, 35, HeadMode::static_cameras, 4);
  c.threads = 1;
  const auto a = run_handeye_experiment(c);
  c.threads = 3;
  const auto b = run_handeye_experiment(c);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(a.settings[0].outcomes[i].error_mm, b.settings[0].outcomes[i].error_mm);
}

TEST(HandeyeExperiment, OnePixelBoundShrinksWithFocalLength) {
  const auto b25 = one_pixel_bound_mm(25, 0.94, 2.05);
  const auto b45 = one_pixel_bound_mm(45, 0.94, 2.05);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(b45[i] / b25[i], 25.0 / 45.0, 0.02);
  // Lateral: Z / f_px per pixel (two cameras share X); depth ≈ Z² / (f_px B) per pixel of
  // disparity.
  const double f_px = 45.0 / (8.8 / 768);
  EXPECT_NEAR(b45[1], 2.05 / f_px * 1e3, 0.05);
  EXPECT_GT(b45[2], b45[0]);
}

// Issue 7 robustness target: after the world changes under a calibration, the uncalibrated loop's
// final error stays where it was (within noise) while calibrated triangulation's grows. Analytic
// corners (σ 0.05 px) keep it fast; the rendered table is in docs/results.md.
TEST(HandeyeExperiment, UncalibratedErrorIsUnchangedWhileCalibratedGrowsUnderCalibrationErrors) {
  auto c = small(CornerMode::analytic, 45, HeadMode::static_cameras, 6);
  std::vector<CalibrationPerturbation> p = default_perturbations();
  ASSERT_EQ(p.front().name, "none");
  const auto r = run_robustness_experiment(c, p);
  ASSERT_EQ(r.rows.size(), p.size());
  const RobustnessRow& none = r.rows.front();
  ASSERT_EQ(none.uncalibrated.count, 6);
  ASSERT_EQ(none.calibrated_absolute.count, 6);
  // With an exact calibration both methods are sub-millimetre.
  EXPECT_LT(none.calibrated_absolute.max_mm, 0.5);
  EXPECT_LT(none.uncalibrated.max_mm, 0.5);
  for (std::size_t k = 1; k < r.rows.size(); ++k) {
    const RobustnessRow& row = r.rows[k];
    EXPECT_EQ(row.uncalibrated.count, 6) << row.perturbation.name;
    // Unchanged within noise: rms within 0.1 mm of the unperturbed rms (its trial-to-trial
    // spread is ≈ 0.1 mm here).
    EXPECT_NEAR(row.uncalibrated.rms_mm, none.uncalibrated.rms_mm, 0.1) << row.perturbation.name;
    // Calibrated absolute positioning: at least 0.5 mm and 4× worse than with its exact
    // calibration.
    EXPECT_GT(row.calibrated_absolute.rms_mm, std::max(0.5, 4 * none.calibrated_absolute.rms_mm))
        << row.perturbation.name;
    EXPECT_GT(row.calibrated_absolute.rms_mm, 2 * row.uncalibrated.rms_mm) << row.perturbation.name;
  }
}

// The servo loop only zooms in, so a final focal length below the start focal (25 mm) used to run
// at 25 mm while being reported, and bounded, at the shorter one (12 and 25 mm gave the same
// errors). Such a setting now starts at its own focal length.
TEST(HandeyeExperiment, FocalBelowTheStartFocalIsTheFocalUsed) {
  const auto c = small(CornerMode::analytic, 12, HeadMode::static_cameras, 1);
  for (int trial = 0; trial < 2; ++trial) {
    const TrialOutcome at12 = run_handeye_trial(c, 12, HeadMode::static_cameras, trial);
    const TrialOutcome at25 = run_handeye_trial(c, 25, HeadMode::static_cameras, trial);
    ASSERT_EQ(at12.status, handeye::ServoStatus::converged) << at12.reason;
    ASSERT_EQ(at25.status, handeye::ServoStatus::converged) << at25.reason;
    EXPECT_GT((at12.error_mm - at25.error_mm).norm(), 1e-6)
        << "trial " << trial << " ran at the start focal";
    const auto bound = one_pixel_bound_mm(12, c.baseline_m, c.depth_m);
    for (int i = 0; i < 3; ++i)
      EXPECT_LT(std::abs(at12.error_mm[i]), bound[static_cast<std::size_t>(i)]) << "axis " << i;
  }
}

// A setting where no trial converged has no error statistics: null in the JSON and a dash in the
// tables, not zeros that read as a perfect result. The one-pixel bound is still given.
TEST(HandeyeExperiment, NoConvergedTrialGivesNullStatisticsNotZeros) {
  HandeyeExperimentResult r;
  r.config.corners = CornerMode::analytic;
  SettingResult s;
  s.focal_mm = 200;
  s.trials = 2;
  s.converged = 0;
  s.status_counts["corner_lost"] = 2;
  for (int i = 0; i < 3; ++i) s.axes[i].expected_max_mm = 0.5;
  r.settings.push_back(s);
  const nlohmann::json j = to_json(r);
  for (const char* axis : {"x", "y", "z"}) {
    const auto& a = j["settings"][0]["axes"][axis];
    for (const char* k : {"max_pos_mm", "max_neg_mm", "mean_mm", "std_mm"})
      EXPECT_TRUE(a[k].is_null()) << axis << k;
    EXPECT_DOUBLE_EQ(a["expected_max_mm"].get<double>(), 0.5);
  }
  EXPECT_TRUE(j["settings"][0]["mean_moves"].is_null());
  EXPECT_EQ(j["settings"][0]["status_counts"]["corner_lost"], 2);
  const std::string md = to_markdown(r, "cmd");
  EXPECT_NE(md.find("| 200 mm | static | 0/2 | X | — | — | — | — | 0.500 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("no converged trial"), std::string::npos) << md;
}

// Z bound ≈ Z² / (f_px B) per pixel of disparity: far from the head (small vergence) doubling the
// baseline halves it and doubling the depth quadruples it; lateral bounds ∝ depth / f. A baseline
// at which the image does not determine depth has no bound (an Error, not NaN in the JSON).
TEST(HandeyeExperiment, OnePixelBoundScalesWithDepthSquaredOverBaselineFocal) {
  const auto a = one_pixel_bound_mm(35, 0.3, 4.0);
  const auto b = one_pixel_bound_mm(35, 0.6, 4.0);
  const auto d = one_pixel_bound_mm(35, 0.3, 8.0);
  const auto f = one_pixel_bound_mm(70, 0.3, 4.0);
  EXPECT_NEAR(a[2] / b[2], 2.0, 0.03);
  EXPECT_NEAR(d[2] / a[2], 4.0, 0.03);
  EXPECT_NEAR(a[2] / f[2], 2.0, 0.01);
  EXPECT_NEAR(d[1] / a[1], 2.0, 0.01);
  EXPECT_THROW(one_pixel_bound_mm(35, 1e-12, 2.0), Error);
}

// The robustness run reports progress (trials × perturbations), as the main run does.
TEST(HandeyeExperiment, RobustnessRunReportsProgress) {
  auto c = small(CornerMode::analytic, 45, HeadMode::static_cameras, 2);
  std::atomic<int> calls{0}, last_total{0};
  c.progress = [&](int, int total) {
    ++calls;
    last_total = total;
  };
  const auto p = default_perturbations();
  const auto r = run_robustness_experiment(c, {p[0], p[1]});
  EXPECT_EQ(calls.load(), 4);
  EXPECT_EQ(last_total.load(), 4);
  EXPECT_FALSE(r.config.progress);
}

// Near targets: the coarse probe moves (unpredicted by the tracker) used to be 6 mm at any depth,
// which at 0.8 m moved the corners out of the tracker's patches in every trial (corner_lost). The
// probe now shrinks with depth, and near trials converge like far ones.
TEST(HandeyeExperiment, NearTargetsConvergeWithRenderedCorners) {
  auto c = small(CornerMode::rendered, 25, HeadMode::static_cameras, 2);
  c.depth_m = 0.8;
  const auto bound = one_pixel_bound_mm(25, c.baseline_m, c.depth_m);
  for (int trial = 0; trial < 2; ++trial) {
    const TrialOutcome o = run_handeye_trial(c, 25, HeadMode::static_cameras, trial);
    ASSERT_EQ(o.status, handeye::ServoStatus::converged) << "trial " << trial << ": " << o.reason;
    for (int i = 0; i < 3; ++i)
      EXPECT_LT(std::abs(o.error_mm[i]), 2 * bound[i]) << "trial " << trial << " axis " << i;
  }
}

// Paper B's feedback claim (visual feedback keeps M current), isolated: start from the map the
// probe moves give on a rig 10 % different (baseline and focal lengths). Every trial still
// converges; without the update the final vertical move lands about 10 % of the 20 mm offset off
// in Y, with Broyden updates a small fraction of that (50 trials at 45 mm: Y mean −2.36 mm with
// none, 0.27 mm with Broyden; docs/results.md).
TEST(HandeyeExperiment, FeedbackUpdateCorrectsADeliberatelyWrongStartMap) {
  double y_mean[2] = {0, 0};
  int k = 0;
  for (handeye::MapUpdate update : {handeye::MapUpdate::none, handeye::MapUpdate::broyden}) {
    auto c = small(CornerMode::analytic, 45, HeadMode::static_cameras, 12);
    c.start_map_rig_error = 0.1;
    c.servo.update = update;
    const SettingResult s = run_handeye_experiment(c).settings[0];
    EXPECT_EQ(s.converged, s.trials) << handeye::to_string(update);
    y_mean[k++] = s.axes[1].mean_mm;
  }
  EXPECT_GT(std::abs(y_mean[0]), 1.0);
  EXPECT_LT(std::abs(y_mean[1]), 0.25 * std::abs(y_mean[0]));
}

// Printed X-corners (the default target) are the same 3-D point in both views, so the spread
// shrinks with focal length where the silhouette corner's did not (docs/handeye.md). Reduced run:
// 6 trials per setting, re-probing after the zoom. 50 trials (docs/results.md): 300/300 converge,
// every axis within the one-pixel bound, |mean| ≤ 0.053 mm at 45 mm; std 45/25 mm: X 0.85 / 0.71,
// Y 0.69 / 0.76, Z 0.62 / 0.49 (static / fixating) — static X is held up by the arm's 20 µm
// repeatability (vision alone 0.78).
TEST(HandeyeExperiment, XCornerTargetsGetMoreAccurateWithFocalLength) {
  HandeyeExperimentConfig c;
  c.trials = 6;
  c.seed = 1;
  c.focal_mm = {25, 45};
  c.corners = CornerMode::xcorner;
  c.servo.after_zoom = handeye::AfterZoom::reprobe;
  c.threads = 2;
  const auto r = run_handeye_experiment(c);
  ASSERT_EQ(r.settings.size(), 4u);
  for (const SettingResult& s : r.settings) {
    EXPECT_EQ(s.converged, s.trials);
    EXPECT_LT(s.tracking_rms_px, 0.08);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::max(s.axes[i].max_pos_mm, -s.axes[i].max_neg_mm), s.axes[i].expected_max_mm)
          << focal_text(s.focal_mm) << " " << to_string(s.mode) << " axis " << i;
      if (s.focal_mm == 45) {
        EXPECT_LE(std::abs(s.axes[i].mean_mm), 0.1) << "axis " << i;
      }
    }
  }
  for (HeadMode mode : {HeadMode::static_cameras, HeadMode::fixating}) {
    const SettingResult *s25 = nullptr, *s45 = nullptr;
    for (const SettingResult& s : r.settings)
      if (s.mode == mode) (s.focal_mm == 25 ? s25 : s45) = &s;
    ASSERT_TRUE(s25 && s45);
    // Depth, the axis the paper's claim is about, and the vision-only lateral error.
    EXPECT_LE(s45->axes[2].std_mm, 0.8 * s25->axes[2].std_mm) << to_string(mode);
    EXPECT_LE(s45->visual_std_mm[0], 0.9 * s25->visual_std_mm[0]) << to_string(mode);
  }
}

// Paper B's zoom claim: after a zoom, scaling M by k = f′/f is enough (no re-probe). X-corners at
// 45 mm, static and fixating: every trial converges within the one-pixel bound (50 trials per
// setting in docs/results.md: 300/300, 45 mm max |error| X 0.22, Y 0.43, Z 1.21 mm).
TEST(HandeyeExperiment, ZoomWithKAloneConvergesWithinTheOnePixelBound) {
  for (HeadMode mode : {HeadMode::static_cameras, HeadMode::fixating}) {
    auto c = small(CornerMode::xcorner, 45, mode, 4);
    c.threads = 2;
    ASSERT_EQ(c.servo.after_zoom, handeye::AfterZoom::k_only);  // the default
    const SettingResult s = run_handeye_experiment(c).settings[0];
    EXPECT_EQ(s.converged, s.trials) << to_string(mode);
    for (int i = 0; i < 3; ++i)
      EXPECT_LE(std::max(s.axes[i].max_pos_mm, -s.axes[i].max_neg_mm), s.axes[i].expected_max_mm)
          << to_string(mode) << " axis " << i;
  }
}
