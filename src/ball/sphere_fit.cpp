#include "stereoguide/ball/sphere_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "stereoguide/geometry/triangulation.hpp"

namespace stereoguide::ball {
namespace {

// Newton on distort(x) = xy_d from x0, for a start already close to the root. The acceptance is
// BrownCamera::undistort's: residual below 1e-13 (1 + |xy_d|) and det J > 0 at the root; iterates
// to the rounding floor (no further improvement, or below 4e-16 (1 + |xy_d|)). nullopt when that is
// not reached within a few steps (the caller then falls back to BrownCamera::undistort).
std::optional<Eigen::Vector2d> undistort_near(const BrownCamera& camera,
                                              const Eigen::Vector2d& xy_d,
                                              const Eigen::Vector2d& x0, Eigen::Matrix2d& J) {
  const double tolerance = 4e-16 * (1 + xy_d.norm()), accept = 1e-13 * (1 + xy_d.norm());
  Eigen::Vector2d x = x0;
  Eigen::Vector2d f = camera.distort(x, &J) - xy_d;
  double residual = f.norm();
  for (int iteration = 0; iteration < 6 && residual > tolerance; ++iteration) {
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-12)) return std::nullopt;
    Eigen::Matrix2d trial_J;
    const Eigen::Vector2d trial = x - J.inverse() * f;
    const Eigen::Vector2d trial_f = camera.distort(trial, &trial_J) - xy_d;
    const double trial_residual = trial_f.norm();
    if (!(trial_residual < residual)) break;  // rounding floor
    x = trial;
    f = trial_f;
    J = trial_J;
    residual = trial_residual;
  }
  if (!(residual < accept) || !(J.determinant() > 0)) return std::nullopt;
  return x;
}

// Unit rays of silhouette pixels. The points come ordered along the silhouette, ≈ 1 px apart, so
// each is undistorted by Newton from its neighbour's root moved by one linear step
// (x_prev + J⁻¹ Δxy_d): 1–2 iterations instead of BrownCamera::undistort's start from the distorted
// point, with the same root and acceptance. The lens' radial monotonicity (BrownCamera::undistort's
// domain check, which holds on a disc about the axis) is checked once, on the point farthest from
// the axis; the first point, and any point the warm start does not settle, go through
// BrownCamera::undistort itself.
std::optional<std::vector<Eigen::Vector3d>> unit_rays(const BrownCamera& camera,
                                                      const std::vector<Eigen::Vector2d>& px) {
  std::vector<Eigen::Vector3d> rays;
  rays.reserve(px.size());
  if (!camera.has_distortion()) {
    for (const auto& q : px) {
      const auto ray = camera.unproject(q);
      if (!ray) return std::nullopt;
      rays.push_back(ray->normalized());
    }
    return rays;
  }
  bool have_prev = false;
  Eigen::Vector2d x_prev = Eigen::Vector2d::Zero(), xd_prev = Eigen::Vector2d::Zero();
  Eigen::Matrix2d J_prev = Eigen::Matrix2d::Identity();
  double farthest_s = -1;
  std::size_t farthest = 0;
  Eigen::Vector2d x_farthest = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < px.size(); ++i) {
    const Eigen::Vector2d xy_d = camera.pixel_to_normalized(px[i]);
    if (!xy_d.allFinite()) return std::nullopt;
    Eigen::Matrix2d J;
    std::optional<Eigen::Vector2d> x;
    if (have_prev)
      x = undistort_near(camera, xy_d, x_prev + J_prev.inverse() * (xy_d - xd_prev), J);
    if (!x) {
      x = camera.undistort(xy_d);
      if (!x) return std::nullopt;
      camera.distort(*x, &J);
    } else if (x->squaredNorm() > farthest_s) {
      farthest_s = x->squaredNorm();
      farthest = i;
      x_farthest = *x;
    }
    have_prev = true;
    x_prev = *x;
    xd_prev = xy_d;
    J_prev = J;
    rays.push_back(Eigen::Vector3d(x->x(), x->y(), 1.0).normalized());
  }
  // The warm starts must not have walked onto a root beyond the lens's fold: the farthest of them
  // is the root undistort itself finds (which checks the radially monotonic region), or none is
  // used.
  if (farthest_s >= 0) {
    const auto u = camera.undistort(camera.pixel_to_normalized(px[farthest]));
    if (!u || (*u - x_farthest).norm() > 1e-9 * (1.0 + x_farthest.norm())) return std::nullopt;
  }
  return rays;
}

// with_rms: also the RMS angular residual (one acos per ray; the stereo fit does not use it).
std::optional<SilhouetteCone> cone_from_rays(const BrownCamera& camera,
                                             const std::vector<Eigen::Vector3d>& rays,
                                             bool with_rms = true) {
  if (rays.size() < 5) return std::nullopt;
  // u_i · w = 1 in least squares: (Σ u uᵀ) w = Σ u.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& u : rays) {
    A += u * u.transpose();
    b += u;
  }
  const Eigen::Vector3d w = A.ldlt().solve(b);
  const double norm = w.norm();
  if (!w.allFinite() || !(norm > 1.0) || w.z() <= 0) return std::nullopt;
  SilhouetteCone cone;
  cone.axis_camera = w / norm;
  cone.half_angle_rad = std::acos(1.0 / norm);
  if (with_rms) {
    double ss = 0;
    for (const auto& u : rays) {
      const double angle = std::acos(std::clamp(u.dot(cone.axis_camera), -1.0, 1.0));
      ss += (angle - cone.half_angle_rad) * (angle - cone.half_angle_rad);
    }
    cone.rms_rad = std::sqrt(ss / static_cast<double>(rays.size()));
  }
  cone.center_projection_px = camera.project(cone.axis_camera);
  return cone;
}

}  // namespace

std::optional<SilhouetteCone> fit_silhouette_cone(const BrownCamera& camera,
                                                  const std::vector<Eigen::Vector2d>& edge_px) {
  const auto rays = unit_rays(camera, edge_px);
  if (!rays) return std::nullopt;
  return cone_from_rays(camera, *rays);
}

std::optional<SphereEstimate> fit_sphere_stereo(const StereoRig& rig,
                                                const std::vector<Eigen::Vector2d>& edge_left_px,
                                                const std::vector<Eigen::Vector2d>& edge_right_px,
                                                const SphereFitOptions& options) {
  const auto rays_l = unit_rays(rig.left, edge_left_px);
  const auto rays_r = unit_rays(rig.right, edge_right_px);
  if (!rays_l || !rays_r) return std::nullopt;
  const auto cone_l = cone_from_rays(rig.left, *rays_l, false);
  const auto cone_r = cone_from_rays(rig.right, *rays_r, false);
  if (!cone_l || !cone_r) return std::nullopt;
  // Start: midpoint triangulation of the two cone axes (through their pixels), R from the left
  // cone.
  const auto start =
      triangulate_midpoint(rig, cone_l->center_projection_px, cone_r->center_projection_px);
  if (!start) return std::nullopt;

  // Rays in the left frame with their origins: left camera at 0, right camera at t_left_right.
  const Eigen::Isometry3d T_left_right = rig.T_left_right();
  struct Ray {
    Eigen::Vector3d origin, u;
  };
  std::vector<Ray> rays;
  rays.reserve(rays_l->size() + rays_r->size());
  for (const auto& u : *rays_l) rays.push_back({Eigen::Vector3d::Zero(), u});
  for (const auto& u : *rays_r)
    rays.push_back({T_left_right.translation(), T_left_right.linear() * u});

  Eigen::Vector3d X = start->p_left;
  double R = X.norm() * std::sin(cone_l->half_angle_rad);
  const double focal = 0.25 * (rig.left.fx + rig.left.fy + rig.right.fx + rig.right.fy);
  const double huber = options.huber_px / focal;

  SphereEstimate est;
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  double weighted_ss = 0, plain_ss = 0;
  for (int it = 0; it < options.max_iterations; ++it) {
    H.setZero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    weighted_ss = plain_ss = 0;
    for (const auto& ray : rays) {
      const Eigen::Vector3d d = X - ray.origin;
      const Eigen::Vector3d c = d.cross(ray.u);
      const double n = c.norm(), D = d.norm();
      if (!(n > 0) || !(D > 0)) continue;
      const double r = (n - R) / D;
      Eigen::Matrix<double, 1, 4> J;
      // ∂n/∂X = (u × c)ᵀ / n;  ∂D/∂X = dᵀ / D;  r = (n − R)/D.
      J.head<3>() = (ray.u.cross(c)).transpose() / (n * D) - (n - R) * d.transpose() / (D * D * D);
      J(3) = -1.0 / D;
      const double w = std::abs(r) <= huber ? 1.0 : huber / std::abs(r);
      H += w * J.transpose() * J;
      g += w * J.transpose() * r;
      weighted_ss += w * r * r;
      plain_ss += r * r;
    }
    const Eigen::Vector4d delta = -H.ldlt().solve(g);
    if (!delta.allFinite()) return std::nullopt;
    X += delta.head<3>();
    R += delta(3);
    est.iterations = it + 1;
    if (delta.norm() < 1e-10) break;
  }
  if (!(R > 0) || !(X.z() > 0) || !X.allFinite()) return std::nullopt;
  const int n = static_cast<int>(rays.size());
  est.center_left = X;
  est.radius_m = R;
  est.edges_used = n;
  est.rms_rad = std::sqrt(plain_ss / n);
  est.rms_px = est.rms_rad * focal;
  const double sigma2 = weighted_ss / std::max(1, n - 4);
  const Eigen::Matrix4d cov = sigma2 * H.inverse();
  est.covariance_left = cov.topLeftCorner<3, 3>();
  return est;
}

}  // namespace stereoguide::ball
