#pragma once
// Internal to sim: a scene prepared for many rays from one origin (one camera centre). Every
// primitive's inverse pose and the origin in its frame are computed once; each ray then costs a
// rotation per primitive plus the analytic intersection (the formulas are next to each one in
// ray_caster.cpp). Shading (texture lookup) is done only for the nearest hit.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "stereoguide/sim/renderer.hpp"
#include "stereoguide/sim/scene.hpp"
#include "texture_kernels.hpp"

namespace stereoguide::sim::detail {

enum class PrimitiveKind { floor, wall, box, stair, sphere, plate, chessboard };

// A rigid frame attached to a primitive: p_local = R_local_world · p_world + t_local_world.
struct LocalFrame {
  Eigen::Matrix3d R_local_world;
  Eigen::Vector3d origin_local;  // the ray origin in this frame
  Eigen::Matrix3d R_world_local;
};

struct Intersection {
  double t = 0;  // distance along the unit ray
  PrimitiveKind kind = PrimitiveKind::floor;
  int index = 0;            // index into the scene's vector of that kind
  Eigen::Vector3d n_local;  // outward normal in the primitive's frame
  Eigen::Vector3d p_local;  // hit point in the primitive's frame
};

class PreparedScene;

struct NearestHit {
  double t = 0;
  PrimitiveKind kind = PrimitiveKind::floor;
  int index = -1;  // −1: nothing hit
  Eigen::Vector3d n_local = Eigen::Vector3d::Zero();
};

// A cone of directions from the scene's origin: every ray of a batch is within half_angle_rad of
// the unit axis (world frame).
struct RayCone {
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitZ();
  double half_angle_rad = 0;
};

// Per-thread scratch of the renderer: lattice hashes of the last texture cells seen on the floor
// and the wall, reused by the next rays, and the batch buffers (the shaded values do not depend on
// it).
struct ShadeCache {
  NoiseCache floor, wall;
  std::vector<NearestHit> hits;
  std::vector<std::uint32_t> floor_samples;
  std::vector<std::uint8_t> active;  // objects a batch's cone can reach (nearest()'s order)
};

class PreparedScene {
 public:
  using NearestHit = detail::NearestHit;
  PreparedScene(const Scene& scene, const Eigen::Vector3d& origin_world);

  // Nearest intersection with t in (t_min, t_max) along origin + t·direction (direction unit).
  std::optional<Intersection> intersect(const Eigen::Vector3d& direction_world,
                                        double t_max = 1e30) const;

  // Lambert-shaded linear RGB of what the ray sees (background if it hits nothing):
  //   rgb = albedo · (ambient + diffuse · max(0, n·l)), n turned toward the viewer.
  Eigen::Vector3d shade(const Eigen::Vector3d& direction_world, ShadeCache* cache = nullptr) const;

  // shade() of `count` rays at once, rgb[i] = shade(directions[i]) bit for bit. Faster: objects
  // whose bounding sphere lies outside `cone` (when given: it must contain every direction) are
  // not tested, and the floor hits are shaded in a loop of their own.
  void shade_batch(const Eigen::Vector3d* directions_world, std::size_t count, Eigen::Vector3d* rgb,
                   ShadeCache& cache, const RayCone* cone = nullptr) const;

  // Full hit description (public cast_ray).
  std::optional<RayHit> hit(const Eigen::Vector3d& direction_world) const;

  const Scene& scene() const { return scene_; }

 private:
  // The nearest hit without its local point; `active` (nullptr: all) flags the objects to test, in
  // the order boxes, stairs, spheres, plates, chessboards.
  NearestHit nearest(const Eigen::Vector3d& direction_world, double t_max,
                     const std::uint8_t* active = nullptr) const;
  Eigen::Vector3d shade_hit(const Intersection& x, const Eigen::Vector3d& direction_world,
                            ShadeCache* cache) const;
  Eigen::Vector3d local_point(PrimitiveKind kind, int index, double t,
                              const Eigen::Vector3d& direction_world) const;
  void describe(const Intersection& x, const Eigen::Vector3d& direction_world,
                Eigen::Vector3d& normal_world, Eigen::Vector3d& albedo, ShadeCache* cache) const;

  const Scene& scene_;
  Eigen::Vector3d origin_world_;
  Eigen::Vector3d light_world_;
  double floor_light_[2] = {0, 0};  // ambient + diffuse·max(0, ±e_z·l): floor normal up, or down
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
  // Every object's bounding sphere in nearest()'s order, for the culling of a batch's cone.
  std::vector<Bound> object_bounds_;
  Eigen::Vector3d wall_normal_world_ = Eigen::Vector3d::Zero();
  double wall_numerator_ = 0;               // offset − n·origin
  std::vector<Eigen::Vector3d> sphere_oc_;  // origin − centre
  std::vector<double> sphere_cc_;           // |origin − centre|² − r²
};

}  // namespace stereoguide::sim::detail
