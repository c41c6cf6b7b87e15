// Paper B's experiment against simulator truth (issue 7 targets, modest trial counts).
#include <gtest/gtest.h>

#include <cmath>

#include "stereoguide/experiments/handeye_experiment.hpp"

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
  const auto r = run_handeye_experiment(c);
  const SettingResult& s = r.settings[0];
  EXPECT_EQ(s.converged, s.trials);
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::max(s.axes[i].max_pos_mm, -s.axes[i].max_neg_mm), s.axes[i].expected_max_mm) << "axis " << i;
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
  // Lateral: Z / f_px per pixel (two cameras share X); depth ≈ Z² / (f_px B) per pixel of disparity.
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
    // Calibrated absolute positioning: at least 0.5 mm and 4× worse than with its exact calibration.
    EXPECT_GT(row.calibrated_absolute.rms_mm, std::max(0.5, 4 * none.calibrated_absolute.rms_mm)) << row.perturbation.name;
    EXPECT_GT(row.calibrated_absolute.rms_mm, 2 * row.uncalibrated.rms_mm) << row.perturbation.name;
  }
}
