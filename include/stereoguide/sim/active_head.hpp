#pragma once
// Simulated active stereo head (robot::ActiveStereoHead; METHODS B3, paper B Fig. 1): two cameras,
// each on its own pan/tilt unit, `baseline_m` apart, with the paper's "general stereo
// configuration" imperfections — a small cyclotorsion and tilt difference of the right camera and
// a vertical offset between the cameras — and a motorised zoom 25–45 mm on a 2/3" sensor
// (8.8 × 6.6 mm, 768 × 576 px, 11.46 µm pixels). The lens model the head reports (focal_mm()) is
// nominal; the true focal length differs from it by a scale and zoom-dependent error, and the
// principal point drifts with zoom, so an uncalibrated controller cannot rely on either.
//
// Head frame (docs/conventions.md world style): origin at the baseline midpoint, x forward,
// y left (toward the left camera), z up. Pan turns a camera about the head's z axis (positive to
// the left), tilt about its own horizontal axis (positive up).
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <random>

#include "stereoguide/camera/brown_camera.hpp"
#include "stereoguide/core/angles.hpp"
#include "stereoguide/robot/active_stereo_head.hpp"
#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/scene.hpp"

namespace stereoguide::sim {

struct ActiveHeadConfig {
  Eigen::Isometry3d T_world_head = Eigen::Isometry3d::Identity();
  double baseline_m = 0.94;
  robot::SensorSpec sensor{};
  robot::ZoomRange zoom{};
  double initial_focal_mm = 25;
  // General stereo configuration (right camera relative to the left), paper B §2.
  double cyclotorsion_rad = 0.4 * kPi / 180;     // roll about the right optical axis
  double tilt_difference_rad = 0.3 * kPi / 180;  // extra tilt of the right camera
  double pan_difference_rad = 0;                 // extra pan of the right camera (vergence error)
  double vertical_offset_m = 0.002;              // right camera above the left
  // Lens truth vs the lens model: f_true = f_nominal (1 + scale_error + zoom_error (f −
  // f_min)/(f_max − f_min)).
  double focal_scale_error_left = 0.004;
  double focal_scale_error_right = -0.003;
  double focal_zoom_error = 0.008;
  Eigen::Vector2d principal_offset_px{3.0, -2.0};  // principal point − image centre at f_min
  Eigen::Vector2d principal_drift_px_per_mm{0.05, 0.04};  // with zoom
  double k1 = -0.03;                                      // radial distortion (normalised units)
  double pan_tilt_sigma_rad = 2e-5;                       // joint repeatability per command
  // Supersample, noise σ (grey), blur σ. A real sensor integrates light over the pixel area; 2 × 2
  // samples (5 coverage levels) left a sub-pixel-phase error of 0.09 px (1σ per axis) in the
  // corner refiner as a plate moved, 4 × 4 (17 levels) 0.03 px, against 0.016 px of pure image
  // noise (measured on rendered plates at 25–45 mm, docs/handeye.md): 4 keeps the simulator's
  // own artefact below the noise that the servo loop averages.
  RenderOptions render{
      .supersample = 4, .noise_sigma = 1.5, .blur_sigma_px = 0.6, .seed = 0, .roi = std::nullopt};
  std::uint64_t seed = 0;
};

class ActiveHead final : public robot::ActiveStereoHead {
 public:
  // `scene_now` returns the world as it is at capture time (the arm moves the reference plate).
  ActiveHead(const ActiveHeadConfig& config, std::function<Scene()> scene_now);

  std::pair<cv::Mat, cv::Mat> capture() override;
  robot::StereoPatches capture_patches(const std::vector<cv::Rect>& left_rects,
                                       const std::vector<cv::Rect>& right_rects) override;
  void set_pan_tilt(robot::HeadCamera camera, const robot::PanTilt& command) override;
  robot::PanTilt pan_tilt(robot::HeadCamera camera) const override;
  void set_focal_mm(double focal_mm) override;
  double focal_mm() const override { return focal_mm_; }
  robot::ZoomRange zoom_range() const override { return config_.zoom; }
  robot::SensorSpec sensor() const override { return config_.sensor; }

  // ---- ground truth (simulator only) ----
  // The true camera model at the current zoom.
  BrownCamera camera(robot::HeadCamera which) const;
  // True camera pose (camera frame, OpenCV axes → world).
  Eigen::Isometry3d T_world_camera(robot::HeadCamera which) const;
  // Joint angles that point a camera's (ideal, error-free) optical axis at p_world.
  robot::PanTilt pan_tilt_toward(robot::HeadCamera which, const Eigen::Vector3d& p_world) const;
  // Project a world point into a camera with the true model; nullopt if behind it.
  std::optional<Eigen::Vector2d> project(robot::HeadCamera which,
                                         const Eigen::Vector3d& p_world) const;
  const ActiveHeadConfig& config() const { return config_; }
  // Move the whole head (as if bumped after calibration).
  void set_T_world_head(const Eigen::Isometry3d& T_world_head) {
    config_.T_world_head = T_world_head;
  }

 private:
  Eigen::Vector3d mount_head(robot::HeadCamera which) const;

  ActiveHeadConfig config_;
  std::function<Scene()> scene_now_;
  std::mt19937_64 rng_;
  double focal_mm_;
  robot::PanTilt commanded_[2];
  robot::PanTilt actual_[2];
  std::uint64_t frame_ = 0;
};

}  // namespace stereoguide::sim
