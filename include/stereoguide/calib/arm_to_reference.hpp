#pragma once
// Arm-to-reference transform from known arm moves (METHODS A2, paper A §III.B).
//
// A point fixed on the arm tip has unknown coordinates p_tool in the tool frame; after arm move i
// (tool position d_i in the arm frame and, optionally, tool orientation R_arm_tool_i) the stereo
// head measures it in the reference frame:
//     p_ref,i = R_ref_arm (R_arm_tool_i p_tool + d_i) + t_ref_arm,   i = 1..n
// Translation-only moves (R_arm_tool_i = I): differences p_ref,i − p̄_ref = R (d_i − d̄) give R by
// Kabsch (Eigen::umeyama, via geometry/rigid_transform.hpp); the common offset
// c = R p_tool + t_ref_arm = p̄_ref − R d̄ is all the data determine: p_tool and t_ref_arm are NOT
// separable then (the result says so). Kabsch is already the least-squares optimum for (R, c).
// With rotating moves: alternating least squares from the Kabsch start — given R, (p_tool, t) is
// linear least squares; given p_tool, R is Kabsch on s_i = R_arm_tool_i p_tool + d_i — each step
// lowers Σ‖residual‖², iterated to convergence.
// Degeneracy: the condition number of the centred move matrix (3 × n, singular values σ1 ≥ σ2 ≥ σ3)
// σ1/σ3; coplanar or collinear moves leave R undetermined. With rotations, the condition number of
// the (p_tool, t) normal matrix decides whether they separate.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace stereoguide::calib {

struct ArmMove {
  Eigen::Vector3d d_arm_m;  // tool position in the arm frame (the known increment)
  std::optional<Eigen::Matrix3d> R_arm_tool;  // tool orientation; nullopt = translation-only move
  Eigen::Vector3d p_ref_m;                    // the tip point measured by stereo, reference frame
};

struct ArmToReferenceOptions {
  int min_moves = 4;                      // METHODS A2: four or more
  double max_condition_number = 1e3;      // of the centred moves (σ1/σ3); above: degenerate
  double max_separation_condition = 1e6;  // of the (p_tool, t) normal matrix
  int max_iterations = 200;
  // Residual RMS above this fraction of the moves' RMS spread: the data are not one rigid motion
  // (p_ref in mm against moves in m gave "rms 220" with exit 0; a mirrored axis 0.13 m for moves
  // spread over 0.2 m). Stereo noise of a few mm against moves of 10 cm is a few %.
  double max_relative_rms = 0.25;
};

struct ArmToReference {
  Eigen::Matrix3d R_ref_arm = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset_ref_m =
      Eigen::Vector3d::Zero();  // R p_tool + t_ref_arm (always determined)
  // Only when the moves include rotations that separate them:
  std::optional<Eigen::Vector3d> p_tool_m;
  std::optional<Eigen::Vector3d> t_ref_arm_m;
  double rms_m = 0;
  std::vector<double> residual_m;  // per move
  double move_condition_number = 0;
  std::optional<double> separation_condition_number;
  int iterations = 0;
};

// Expected failure: a degenerate move set (the reason says which and the condition number), or
// measurements that no rigid transform explains (max_relative_rms).
struct ArmToReferenceResult {
  std::optional<ArmToReference> solution;
  std::string failure_reason;  // empty when solution is set
  double move_condition_number = 0;
};

// Throws Error (`where` names the source) on fewer than min_moves moves or non-finite values.
ArmToReferenceResult calibrate_arm_to_reference(const std::vector<ArmMove>& moves,
                                                const ArmToReferenceOptions& options = {},
                                                const std::string& where = "moves");

// moves.json (docs/calibration.md): {"moves": [{"delta_m": [x,y,z], "p_ref_m": [x,y,z],
// "R_arm_tool": [[r00,r01,r02],[r10,r11,r12],[r20,r21,r22]] (optional)}, ...]}.
// Throws Error naming file and key on malformed input (including NaN, written as null or "nan", and
// unknown keys in a move: a misspelt R_arm_tool would silently drop the rotation).
std::vector<ArmMove> read_moves_file(const std::string& path);

}  // namespace stereoguide::calib
