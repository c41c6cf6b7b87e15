#include "stereoguide/stairs/stair_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "stereoguide/core/angles.hpp"
#include "stereoguide/geometry/plane_homography.hpp"
#include "stereoguide/geometry/triangulation.hpp"

namespace stereoguide::stairs {

namespace {

constexpr double kRadToDeg = 180.0 / kPi;

Eigen::Vector3d ray_of_ideal(const BrownCamera& cam, const Eigen::Vector2d& q_ideal) {
  return cam.pixel_to_normalized(q_ideal).homogeneous();
}

}  // namespace

std::optional<Eigen::Vector2d> to_ideal_px(const BrownCamera& cam, const Eigen::Vector2d& q_px) {
  const auto xy = cam.undistort(cam.pixel_to_normalized(q_px));
  if (!xy) return std::nullopt;
  return cam.normalized_to_pixel(*xy);
}

Eigen::Vector2d to_distorted_px(const BrownCamera& cam, const Eigen::Vector2d& q_ideal) {
  return cam.normalized_to_pixel(cam.distort(cam.pixel_to_normalized(q_ideal)));
}

std::optional<Eigen::Vector3d> floor_point_of_ideal_px(const StereoRig& rig,
                                                       const Eigen::Vector2d& q_ideal) {
  return intersect_ray_plane(Eigen::Vector3d::Zero(), ray_of_ideal(rig.left, q_ideal),
                             rig.ground->normal_left, rig.ground->d_m);
}

std::optional<double> height_on_riser(const StereoRig& rig, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const features::RefinedLine& line) {
  const Eigen::Vector3d n_floor = rig.ground->normal_left;
  Eigen::Vector3d m = n_floor.cross(b - a);
  if (m.norm() < 1e-9) return std::nullopt;
  m.normalize();
  const double dm = -m.dot(a);
  double sum = 0;
  int k = 0;
  for (int s = 0; s <= 8; ++s) {
    const double t = line.t_min + (line.t_max - line.t_min) * s / 8.0;
    const auto p = intersect_ray_plane(Eigen::Vector3d::Zero(),
                                       ray_of_ideal(rig.left, line.point_at(t)), m, dm);
    if (!p) continue;
    sum += rig.ground->signed_distance_m(*p);
    ++k;
  }
  if (k == 0) return std::nullopt;
  return sum / k;
}

std::optional<double> riser_top_coverage(const StereoRig& rig, const features::RefinedLine& base,
                                         const features::RefinedLine& top) {
  const auto a = floor_point_of_ideal_px(rig, base.start()),
             b = floor_point_of_ideal_px(rig, base.end());
  if (!a || !b) return std::nullopt;
  const Eigen::Vector3d ab = *b - *a;
  const double len = ab.norm();
  Eigen::Vector3d m = rig.ground->normal_left.cross(ab);
  if (len < 1e-9 || m.norm() < 1e-9) return std::nullopt;
  m.normalize();
  const Eigen::Vector3d dir = ab / len;
  double t[2];
  for (int e = 0; e < 2; ++e) {
    const auto p =
        intersect_ray_plane(Eigen::Vector3d::Zero(),
                            ray_of_ideal(rig.left, e ? top.end() : top.start()), m, -m.dot(*a));
    if (!p) return std::nullopt;
    t[e] = dir.dot(*p - *a);
  }
  const double overlap = std::min(std::max(t[0], t[1]), len) - std::max(std::min(t[0], t[1]), 0.0);
  return std::max(0.0, overlap) / len;
}

features::RefinedLine reversed(features::RefinedLine line) {
  line.normal = -line.normal;
  line.offset_px = -line.offset_px;
  line.direction = -line.direction;
  std::swap(line.t_min, line.t_max);
  line.t_min = -line.t_min;
  line.t_max = -line.t_max;
  return line;
}

LineSegmentPx segment_px(const BrownCamera& cam, const features::RefinedLine& line) {
  return {to_distorted_px(cam, line.start()), to_distorted_px(cam, line.end())};
}

FloorLineMeasure measure_floor_line(const GroundPlane& ground, const Eigen::Vector3d& a_left,
                                    const Eigen::Vector3d& b_left) {
  // Floor frame (geometry/plane_homography.hpp): origin under the camera, x forward, y left, z up.
  const Eigen::Isometry3d T_lf = T_left_floor(ground);
  const Eigen::Isometry3d T_fl = T_lf.inverse();
  const Eigen::Vector2d a = (T_fl * a_left).head<2>(), b = (T_fl * b_left).head<2>();
  const Eigen::Vector2d dir = (b - a).normalized();
  Eigen::Vector2d nrm(-dir.y(), dir.x());
  // Normal pointing away from the robot: the origin lies behind the line.
  if (nrm.dot(a) < 0) nrm = -nrm;
  FloorLineMeasure m;
  m.distance_m = nrm.dot(a);
  m.yaw_deg = std::atan2(nrm.y(), nrm.x()) * kRadToDeg;
  m.normal_away_left = T_lf.linear() * Eigen::Vector3d(nrm.x(), nrm.y(), 0);
  return m;
}

}  // namespace stereoguide::stairs
