#include "stereoguide/sim/active_head.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/error.hpp"
#include "stereoguide/geometry/poses.hpp"

namespace stereoguide::sim {

namespace {
int index(robot::HeadCamera c) { return c == robot::HeadCamera::left ? 0 : 1; }
}  // namespace

ActiveHead::ActiveHead(const ActiveHeadConfig& config, std::function<Scene()> scene_now)
    : config_(config),
      scene_now_(std::move(scene_now)),
      rng_(config.seed),
      focal_mm_(config.initial_focal_mm) {
  SG_EXPECTS(config.baseline_m > 0 && config.zoom.min_focal_mm > 0 &&
             config.zoom.max_focal_mm >= config.zoom.min_focal_mm);
  focal_mm_ = std::clamp(focal_mm_, config.zoom.min_focal_mm, config.zoom.max_focal_mm);
}

Eigen::Vector3d ActiveHead::mount_head(robot::HeadCamera which) const {
  if (which == robot::HeadCamera::left) return {0, 0.5 * config_.baseline_m, 0};
  return {0, -0.5 * config_.baseline_m, config_.vertical_offset_m};
}

BrownCamera ActiveHead::camera(robot::HeadCamera which) const {
  const auto& s = config_.sensor;
  const double span = std::max(1e-9, config_.zoom.max_focal_mm - config_.zoom.min_focal_mm);
  const double zoom_frac = (focal_mm_ - config_.zoom.min_focal_mm) / span;
  const double scale_err = which == robot::HeadCamera::left ? config_.focal_scale_error_left
                                                            : config_.focal_scale_error_right;
  const double f_true_mm = focal_mm_ * (1.0 + scale_err + config_.focal_zoom_error * zoom_frac);
  BrownCamera cam;
  cam.fx = f_true_mm / s.pixel_pitch_x_mm();
  cam.fy = f_true_mm / s.pixel_pitch_y_mm();
  const Eigen::Vector2d pp =
      Eigen::Vector2d(s.centre_u_px(), s.centre_v_px()) + config_.principal_offset_px +
      (focal_mm_ - config_.zoom.min_focal_mm) * config_.principal_drift_px_per_mm;
  cam.cx = pp.x();
  cam.cy = pp.y();
  cam.dist = {config_.k1, 0, 0, 0, 0, 0, 0, 0};
  cam.model = DistortionModel::k5;
  cam.width = s.width_px;
  cam.height = s.height_px;
  return cam;
}

Eigen::Isometry3d ActiveHead::T_world_camera(robot::HeadCamera which) const {
  const robot::PanTilt& pt = actual_[index(which)];
  const bool right = which == robot::HeadCamera::right;
  const double tilt = pt.tilt_rad + (right ? config_.tilt_difference_rad : 0.0);
  const double roll = right ? config_.cyclotorsion_rad : 0.0;
  const double pan = pt.pan_rad + (right ? config_.pan_difference_rad : 0.0);
  // R_head_camera = Rz(pan) · Ry(−tilt) · Rx(roll) · R_forward (body x forward → OpenCV axes).
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix() *
                            R_world_camera_forward();
  Eigen::Isometry3d T_head_camera = Eigen::Isometry3d::Identity();
  T_head_camera.linear() = R;
  T_head_camera.translation() = mount_head(which);
  return config_.T_world_head * T_head_camera;
}

robot::PanTilt ActiveHead::pan_tilt_toward(robot::HeadCamera which,
                                           const Eigen::Vector3d& p_world) const {
  const Eigen::Vector3d d = config_.T_world_head.inverse() * p_world - mount_head(which);
  return {std::atan2(d.y(), d.x()), std::atan2(d.z(), std::hypot(d.x(), d.y()))};
}

std::optional<Eigen::Vector2d> ActiveHead::project(robot::HeadCamera which,
                                                   const Eigen::Vector3d& p_world) const {
  const Eigen::Vector3d p_cam = T_world_camera(which).inverse() * p_world;
  return camera(which).project_if_in_front(p_cam);
}

void ActiveHead::set_pan_tilt(robot::HeadCamera camera, const robot::PanTilt& command) {
  std::normal_distribution<double> n(0.0, config_.pan_tilt_sigma_rad);
  commanded_[index(camera)] = command;
  actual_[index(camera)] = {command.pan_rad + n(rng_), command.tilt_rad + n(rng_)};
}

robot::PanTilt ActiveHead::pan_tilt(robot::HeadCamera camera) const {
  return commanded_[index(camera)];
}

void ActiveHead::set_focal_mm(double focal_mm) {
  focal_mm_ = std::clamp(focal_mm, config_.zoom.min_focal_mm, config_.zoom.max_focal_mm);
}

std::pair<cv::Mat, cv::Mat> ActiveHead::capture() {
  const Scene scene = scene_now_();
  RenderOptions opt = config_.render;
  opt.roi.reset();
  opt.seed = config_.seed * 1000003ULL + 2 * (frame_++);
  cv::Mat left = render_view(scene, camera(robot::HeadCamera::left),
                             T_world_camera(robot::HeadCamera::left), opt);
  opt.seed += 1;
  cv::Mat right = render_view(scene, camera(robot::HeadCamera::right),
                              T_world_camera(robot::HeadCamera::right), opt);
  return {left, right};
}

robot::StereoPatches ActiveHead::capture_patches(const std::vector<cv::Rect>& left_rects,
                                                 const std::vector<cv::Rect>& right_rects) {
  const Scene scene = scene_now_();
  const cv::Rect full(0, 0, config_.sensor.width_px, config_.sensor.height_px);
  robot::StereoPatches out;
  const std::uint64_t base_seed = config_.seed * 1000003ULL + 1000 * (frame_++);
  std::uint64_t k = 0;
  for (int c = 0; c < 2; ++c) {
    const auto which = c == 0 ? robot::HeadCamera::left : robot::HeadCamera::right;
    const BrownCamera cam = camera(which);
    const Eigen::Isometry3d T = T_world_camera(which);
    for (const cv::Rect& r : c == 0 ? left_rects : right_rects) {
      const cv::Rect clipped = r & full;
      robot::ImagePatch patch{clipped, cv::Mat()};
      if (clipped.area() > 0) {
        RenderOptions opt = config_.render;
        opt.roi = clipped;
        opt.seed = base_seed + (k++);
        const cv::Mat img = render_view(scene, cam, T, opt);
        patch.image = img.rows == clipped.height && img.cols == clipped.width
                          ? img.clone()
                          : img(clipped).clone();
      }
      (c == 0 ? out.left : out.right).push_back(std::move(patch));
    }
  }
  return out;
}

}  // namespace stereoguide::sim
