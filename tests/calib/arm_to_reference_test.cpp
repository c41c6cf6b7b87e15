// METHODS A2 against known truth; degeneracy and bad input; the hand-eye study's sanity bounds.
#include "stereoguide/calib/arm_to_reference.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "stereoguide/calib/hand_eye_study.hpp"
#include "stereoguide/core/error.hpp"
#include "support/test_support.hpp"

namespace stereoguide::calib {
namespace {

struct Truth {
  Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.8, Eigen::Vector3d(0.3, -1, 0.4).normalized()).toRotationMatrix();
  Eigen::Vector3d t{0.4, -0.1, 0.9};
  Eigen::Vector3d p_tool{0.02, -0.01, 0.12};
};

std::vector<ArmMove> make_moves(const Truth& tr, int n, bool rotate, double noise_m, unsigned seed,
                                bool planar = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> nn(0, noise_m);
  std::vector<ArmMove> moves;
  for (int i = 0; i < n; ++i) {
    ArmMove m;
    m.d_arm_m = 0.1 * Eigen::Vector3d(u(rng), u(rng), planar ? 0.0 : u(rng));
    if (rotate)
      m.R_arm_tool =
          Eigen::AngleAxisd(0.6 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
              .toRotationMatrix();
    const Eigen::Matrix3d Ri = m.R_arm_tool ? *m.R_arm_tool : Eigen::Matrix3d::Identity();
    m.p_ref_m =
        tr.R * (Ri * tr.p_tool + m.d_arm_m) + tr.t + Eigen::Vector3d(nn(rng), nn(rng), nn(rng));
    moves.push_back(m);
  }
  return moves;
}

TEST(ArmToReference, TranslationOnlyGivesRotationAndCommonOffset) {
  const Truth tr;
  const auto r = calibrate_arm_to_reference(make_moves(tr, 8, false, 0.0, 1));
  ASSERT_TRUE(r.solution) << r.failure_reason;
  EXPECT_TRUE(r.solution->R_ref_arm.isApprox(tr.R, 1e-10));
  EXPECT_LT((r.solution->offset_ref_m - (tr.R * tr.p_tool + tr.t)).norm(), 1e-10);
  EXPECT_FALSE(r.solution->p_tool_m.has_value());  // not separable without rotations
  EXPECT_LT(r.solution->rms_m, 1e-10);
}

TEST(ArmToReference, NoisyMovesWithRotationsSeparateToolPointAndTranslation) {
  const Truth tr;
  const auto r = calibrate_arm_to_reference(make_moves(tr, 12, true, 0.0005, 2));
  ASSERT_TRUE(r.solution) << r.failure_reason;
  ASSERT_TRUE(r.solution->p_tool_m.has_value());
  const double angle = Eigen::AngleAxisd(r.solution->R_ref_arm.transpose() * tr.R).angle();
  EXPECT_LT(angle, 0.01);
  EXPECT_LT((*r.solution->p_tool_m - tr.p_tool).norm(), 0.003);
  EXPECT_LT((*r.solution->t_ref_arm_m - tr.t).norm(), 0.003);
  EXPECT_NEAR(r.solution->rms_m, 0.0005 * std::sqrt(3.0), 0.0005);
}

TEST(ArmToReference, CoplanarMovesAreDegenerate) {
  const auto r = calibrate_arm_to_reference(make_moves(Truth{}, 8, false, 0.0, 3, true));
  EXPECT_FALSE(r.solution.has_value());
  EXPECT_NE(r.failure_reason.find("degenerate"), std::string::npos);
  EXPECT_GT(r.move_condition_number, 1e3);
}

TEST(ArmToReference, TooFewMovesOrNaNThrow) {
  EXPECT_THROW(calibrate_arm_to_reference(make_moves(Truth{}, 3, false, 0, 4)), Error);
  auto moves = make_moves(Truth{}, 6, false, 0, 5);
  moves[2].p_ref_m.y() = std::nan("");
  EXPECT_THROW(calibrate_arm_to_reference(moves), Error);
}

// Measurements no rigid motion explains are an expected failure, not a solution with a large rms:
// one axis of p_ref mirrored (was: exit 0, R wrong, rms 0.13 m for moves spread over 0.2 m).
TEST(ArmToReference, MirroredMeasurementsDoNotFit) {
  auto moves = make_moves(Truth{}, 8, false, 0.0005, 6);
  EXPECT_TRUE(calibrate_arm_to_reference(moves).solution.has_value());
  for (auto& m : moves) m.p_ref_m.x() = -m.p_ref_m.x();
  const auto r = calibrate_arm_to_reference(moves);
  EXPECT_FALSE(r.solution.has_value());
  EXPECT_NE(r.failure_reason.find("do not fit one rigid transform"), std::string::npos)
      << r.failure_reason;
}

TEST(MovesFile, ReadsAndRejectsNaN) {
  stereoguide::testing::ScratchDir dir;
  const auto ok = dir / "moves.json";
  std::ofstream(ok) << R"({"moves": [{"delta_m": [0.1, 0, 0], "p_ref_m": [1, 2, 3]},
                                     {"delta_m": [0, 0.1, 0], "p_ref_m": [1, 2, 3], "R_arm_tool": [[1,0,0],[0,1,0],[0,0,1]]}]})";
  const auto moves = read_moves_file(ok.string());
  ASSERT_EQ(moves.size(), 2u);
  EXPECT_DOUBLE_EQ(moves[0].d_arm_m.x(), 0.1);
  EXPECT_TRUE(moves[1].R_arm_tool.has_value());
  const auto bad = dir / "bad.json";
  std::ofstream(bad) << R"({"moves": [{"delta_m": [0.1, NaN, 0], "p_ref_m": [1, 2, 3]}]})";
  EXPECT_THROW(read_moves_file(bad.string()), Error);
  std::ofstream(bad) << R"({"moves": [{"delta_m": [0.1, null, 0], "p_ref_m": [1, 2, 3]}]})";
  try {
    read_moves_file(bad.string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("delta_m[1]"), std::string::npos) << e.what();
  }
}

TEST(HandEyeStudy, AllMethodsRecoverXWithinNoiseBounds) {
  HandEyeStudyOptions o;
  o.trials = 30;
  const auto stats = run_hand_eye_study(o);
  ASSERT_EQ(stats.size(), 5u);
  for (const auto& s : stats) {
    // 0.1° / 1 mm noise on 10 poses: errors of the order of the noise, never gross.
    EXPECT_LT(s.rotation_mean_deg, 0.3) << to_string(s.method);
    EXPECT_LT(s.rotation_max_deg, 1.0) << to_string(s.method);
    EXPECT_LT(s.translation_mean_m, 0.01) << to_string(s.method);
    EXPECT_GT(s.rotation_mean_deg, 0.0);
    EXPECT_LE(s.failures, o.trials / 10) << to_string(s.method);
  }
  // Same seed, same numbers (trials seeded from (seed, i), independent of threads).
  const auto again = run_hand_eye_study(o);
  EXPECT_DOUBLE_EQ(again[0].rotation_mean_deg, stats[0].rotation_mean_deg);
}

}  // namespace
}  // namespace stereoguide::calib
