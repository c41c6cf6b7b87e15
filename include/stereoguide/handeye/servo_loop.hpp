#pragma once
// Uncalibrated hand-eye servo loop with an active stereo head (METHODS B2–B3, paper B §2–4).
//
// Stages (all in the robot base frame; the camera-to-robot transform is never used):
//  1. acquire   — measure F and T in both images (all-or-nothing; a lost corner is re-measured
//                 `reacquire_attempts` times, then the loop stops with corner_lost).
//  2. probe     — three orthogonal reference moves of coarse_probe_m give M (paper: "three
//                 orthogonal movements"; frames_coarse per measurement, M only needs to be rough
//                 here), and a 4×3 image Jacobian of F used only to predict where the tracker
//                 should look after a move.
//  3. approach  — goal w* = (0, 0, −h) (first −2h if vertical_descent, then a vertical move of h
//                 with feedback on): keep F a vertical offset h above T so it never occludes the
//                 target corner; step d = M⁻¹e − w*, clipped to max_step_m and scaled by far_gain
//                 while |d| > far_distance_m (e is only qualitative far away), then full steps
//                 (quantitative near). M is updated by visual feedback after every move (Broyden or
//                 RLS). Within zoom_distance_m: fixate (pan/tilt T onto the image centre row +
//                 offset) if asked, then zoom to target_focal_mm and rescale M by k = f′/f
//                 (B Eq. 5; k from the lens model or the image-size ratio, both measured).
//  4. fine      — within fine_trigger_m of the offset goal, servo until |d| < fine_tolerance_m.
//                 after_zoom = k_only (paper B's claim: after a zoom, M scaled by k = f′/f is
//                 enough) goes on with M as it is; reprobe first re-probes M locally with
//                 fine_probe_m moves (the head may have moved and zoomed).
//  5. final     — one-shot move d = M⁻¹e (removes the offset) with visual feedback off (paper §4).
// A zoom change the loop did not command (mid-approach) rescales M by the lens model's k; a
// measurement or probe that straddles it is discarded and redone.
// Stopping rules and faults give a status with its reason; the arm is never sent on a move computed
// from a failed measurement or a near-singular map; divergence stops the loop where it is.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "stereoguide/handeye/corner_source.hpp"
#include "stereoguide/handeye/image_robot_map.hpp"
#include "stereoguide/handeye/relative_disparity.hpp"
#include "stereoguide/robot/active_stereo_head.hpp"
#include "stereoguide/robot/arm.hpp"

namespace stereoguide::handeye {

enum class ZoomFactorSource { lens_model, image_size };

// What the loop does to M after the zoom (and fixation): nothing beyond B Eq. 5's k (the paper's
// method), or a local re-probe with fine_probe_m moves before the fine stage.
enum class AfterZoom { k_only, reprobe };

// An image-to-robot map to start from instead of the coarse probe (e.g. one probed on another
// rig), with the 4×3 image Jacobian of F (u_l, v_l, u_r, v_r per metre of arm motion) the tracker
// uses to predict where F moves.
struct InitialMap {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 4, 3> J = Eigen::Matrix<double, 4, 3>::Zero();
};

struct ServoConfig {
  RsdOptions rsd{};
  MapOptions map{};
  MapUpdate update = MapUpdate::broyden;
  // Feedback updates use only moves at least this long: on shorter ones Δe is dominated by
  // tracking noise and a rank-one update corrupts M (measured: docs/handeye.md).
  double min_update_step_m = 0.003;
  double coarse_probe_m = 0.006;
  double fine_probe_m = 0.02;
  double vertical_offset_m = 0.02;  // h
  // The approach first aims at 2h above the target and descends the last h vertically, with
  // feedback on: that move's Broyden update makes M's vertical column the secant next to the final
  // move's path — the only column the final vertical move uses. Without it, after_zoom = k_only
  // lands with M's vertical column from the coarse probe 10–15 cm away (measured on noise-free
  // corners at 45 mm: Y error max 1.38 mm, 2.6 × the one-pixel bound; docs/handeye.md).
  bool vertical_descent = true;
  double max_step_m = 0.08;
  double far_distance_m = 0.03;
  double far_gain = 0.6;
  double zoom_distance_m = 0.04;
  std::optional<double> target_focal_mm;  // zoom to this before the fine stage (none: keep)
  ZoomFactorSource zoom_source = ZoomFactorSource::image_size;
  AfterZoom after_zoom = AfterZoom::k_only;
  std::optional<InitialMap> initial_map;  // none: probe with coarse_probe_m moves
  bool fixate = false;
  double fixation_offset_px = 0;  // T is fixated this far below the centre row (v + offset)
  int fixation_iterations = 3;
  double fine_trigger_m = 0.002;
  double fine_tolerance_m = 30e-6;
  // The fine stage must reach this to allow the final move. The final move d = M⁻¹e removes the
  // residual with the offset, so the gate only guards against a long open-loop move on a bad M;
  // with rendered corners the fine residual is noise-limited (0.1–0.5 mm at 45 mm) and a 0.3 mm
  // gate failed 8–21 of 50 trials per setting that would have landed as well as the rest.
  double final_max_residual_m = 2e-3;
  int max_iterations = 40;
  int max_fine_iterations = 6;
  int frames_coarse = 1;
  int frames_fine = 3;
  int reacquire_attempts = 2;
  double divergence_factor = 3.0;  // residual above this × its best value ...
  int divergence_patience = 3;     // ... for this many iterations in a row: diverged
  double settle_timeout_s = 20;
};

enum class ServoStatus {
  converged,              // final move done
  corner_lost,            // F or T lost in an image and not re-acquired
  ratio_ill_conditioned,  // rsd could not be formed (per_point with |v| too small)
  map_singular,           // M near-singular even after re-probing
  diverged,               // residual kept growing
  outside_workspace,      // the arm refused a command (target outside the workspace)
  iteration_limit,        // no convergence within max_iterations
  arm_timeout,            // the arm did not settle
};

struct ZoomRecord {
  double from_focal_mm = 0, to_focal_mm = 0;
  double k_lens_model = 1;             // f′/f from the head's lens model
  std::optional<double> k_image_size;  // ratio of image distances (static scene, before/after)
  double k_used = 1;
};

struct ServoResult {
  ServoStatus status = ServoStatus::iteration_limit;
  std::string reason;
  int iterations = 0;    // approach + fine steps
  int moves = 0;         // arm moves, probes included
  int measurements = 0;  // measure() calls
  std::optional<ZoomRecord> zoom;
  Eigen::Vector3d final_move_base_m = Eigen::Vector3d::Zero();
  double final_residual_m = 0;  // |d| at the end of the fine stage
  int unexpected_zoom_changes =
      0;  // zoom changes the loop did not command (absorbed by k, B Eq. 5)
  std::vector<double> residual_history_m;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
};

// A configuration from outside the program (a Python caller, a config file) checked: throws Error
// naming `where` and the field unless max_iterations >= 1, the probe and step lengths and the
// tolerance are positive (metres) and target_focal_mm, when given, is positive.
void validate_servo_config(const ServoConfig& config, const std::string& where);

class ServoLoop {
 public:
  explicit ServoLoop(const ServoConfig& config) : config_(config) {}
  ServoResult run(robot::Arm& arm, robot::ActiveStereoHead& head,
                  StereoCornerSource& corners) const;
  const ServoConfig& config() const { return config_; }

 private:
  ServoConfig config_;
};

const char* to_string(ServoStatus status);
const char* to_string(ZoomFactorSource source);
const char* to_string(AfterZoom after_zoom);  // "k-only", "reprobe"
std::optional<AfterZoom> after_zoom_from_string(const std::string& name);

}  // namespace stereoguide::handeye
