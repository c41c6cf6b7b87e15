#pragma once
// Internal to sim: a scene prepared for many rays from one origin (one camera centre). Every
// primitive's inverse pose and the origin in its frame are computed once; each ray then costs a
// rotation per primitive plus the analytic intersection (the formulas are next to each one in
// ray_caster.cpp). Shading (texture lookup) is done only for the nearest hit.
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/scene.hpp"

namespace stereoguide::sim::detail {

enum class PrimitiveKind { floor, wall, box, stair, sphere, plate, chessboard };

// A rigid frame attached to a primitive: p_local = R_local_world · p_world + t_local_world.
struct LocalFrame {
  Eigen::Matrix3d R_local_world;
  Eigen::Vector3d origin_local;  // the ray origin in this frame
  Eigen::Matrix3d R_world_local;
};

struct Intersection {
  double t = 0;                  // distance along the unit ray
  PrimitiveKind kind = PrimitiveKind::floor;
  int index = 0;                 // index into the scene's vector of that kind
  Eigen::Vector3d n_local;       // outward normal in the primitive's frame
  Eigen::Vector3d p_local;       // hit point in the primitive's frame
};

class PreparedScene {
 public:
  PreparedScene(const Scene& scene, const Eigen::Vector3d& origin_world);

  // Nearest intersection with t in (t_min, t_max) along origin + t·direction (direction unit).
  std::optional<Intersection> intersect(const Eigen::Vector3d& direction_world, double t_max = 1e30) const;

  // Lambert-shaded linear RGB of what the ray sees (background if it hits nothing):
  //   rgb = albedo · (ambient + diffuse · max(0, n·l)), n turned toward the viewer.
  Eigen::Vector3d shade(const Eigen::Vector3d& direction_world) const;

  // Full hit description (public cast_ray).
  std::optional<RayHit> hit(const Eigen::Vector3d& direction_world) const;

  const Scene& scene() const { return scene_; }

 private:
  Eigen::Vector3d local_point(PrimitiveKind kind, int index, double t, const Eigen::Vector3d& direction_world) const;
  void describe(const Intersection& x, const Eigen::Vector3d& direction_world, Eigen::Vector3d& normal_world,
                Eigen::Vector3d& albedo) const;

  const Scene& scene_;
  Eigen::Vector3d origin_world_;
  Eigen::Vector3d light_world_;
  // Wall: in-plane basis for texture coordinates.
  Eigen::Matrix3d R_wall_world_ = Eigen::Matrix3d::Identity();
  std::vector<LocalFrame> boxes_, stairs_, plates_, chessboards_;
  // Bounding spheres (world centre, radius²) for a cheap reject before the exact test.
  struct Bound {
    Eigen::Vector3d center_world;
    double radius_sq;
    bool origin_inside;
  };
  std::vector<Bound> box_bounds_, stair_bounds_, plate_bounds_, board_bounds_;
};

}  // namespace stereoguide::sim::detail
