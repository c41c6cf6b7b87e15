#include "ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stereoguide::sim::detail {

namespace {

constexpr double kEps = 1e-9;  // smallest accepted ray distance (m)
constexpr double kInf = std::numeric_limits<double>::infinity();

LocalFrame make_frame(const Eigen::Isometry3d& T_world_local, const Eigen::Vector3d& origin_world) {
  LocalFrame f;
  f.R_world_local = T_world_local.linear();
  f.R_local_world = f.R_world_local.transpose();
  f.origin_local = f.R_local_world * (origin_world - T_world_local.translation());
  return f;
}

// Slab test against the axis-aligned box [lo, hi] (Kay & Kajiya): the ray o + t d is inside the
// box for t in [max_i t_i,near, min_i t_i,far] with t_i = (lo_i − o_i)/d_i, (hi_i − o_i)/d_i.
// Returns the entry distance and the entry face's outward normal (±e_axis). A ray starting inside
// the box is not reported (the simulator never puts a camera inside a solid).
// inv_d holds 1/d_i (computed once per ray and primitive, shared by a staircase's blocks).
bool slab_entry(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& inv_d,
                const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double t_max, double& t_hit,
                Eigen::Vector3d& n) {
  double t0 = -kInf, t1 = kInf;
  int axis = -1;
  double sign = 0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    const double inv = inv_d[i];
    double ta = (lo[i] - o[i]) * inv, tb = (hi[i] - o[i]) * inv;
    double s = -1;  // entering through lo (normal −e_i) when d_i > 0
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1;
    }
    if (ta > t0) {
      t0 = ta;
      axis = i;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (axis < 0 || !(t0 > kEps) || !(t0 < t_max)) return false;
  t_hit = t0;
  n = Eigen::Vector3d::Zero();
  n[axis] = sign;
  return true;
}

// 1/d_i for the slab tests (0 where d_i = 0: those axes are handled by a containment test).
inline Eigen::Vector3d inverse_direction(const Eigen::Vector3d& d) {
  return {d.x() != 0.0 ? 1.0 / d.x() : 0.0, d.y() != 0.0 ? 1.0 / d.y() : 0.0,
          d.z() != 0.0 ? 1.0 / d.z() : 0.0};
}

// Can the ray enter the box [lo, hi] at some t in (kEps, t_max)? The same slab arithmetic as
// slab_entry, so for a box inside [lo, hi] a miss here implies a miss there (rounding is
// monotonic): a staircase tests its bounding box once before its blocks.
bool slab_overlaps(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& inv_d,
                   const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double t_max) {
  double t0 = -kInf, t1 = kInf;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    double ta = (lo[i] - o[i]) * inv_d[i], tb = (hi[i] - o[i]) * inv_d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return t1 > kEps && t0 < t_max;
}

// The parameter interval where the 2-D line o + s d lies inside the rounded rectangle
// [0, w] × [0, h] with corner radius r (the set of points within r of the inner rectangle
// [r, w−r] × [r, h−r]). First clip to the outer rectangle; if the entry (exit) point lies in a
// corner square outside the quarter disc, the true entry (exit) is on that corner's circle |o + s d
// − c|² = r²: every path from the corner square into the rest of the shape crosses the arc, because
// the disc covers the square's inner sides. `edge` receives the entry side (0: x=0, 1: x=w, 2: y=0,
// 3: y=h) or 4 + corner when the entry is on an arc.
bool rounded_rect_interval(const Eigen::Vector2d& o, const Eigen::Vector2d& d, double w, double h,
                           double r, double& s0, double& s1, int& edge,
                           Eigen::Vector2d& corner_center) {
  s0 = -kInf;
  s1 = kInf;
  edge = -1;
  const double lo[2] = {0, 0}, hi[2] = {w, h};
  for (int i = 0; i < 2; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    const double inv = 1.0 / d[i];
    double ta = (lo[i] - o[i]) * inv, tb = (hi[i] - o[i]) * inv;
    int e = 2 * i;
    if (ta > tb) {
      std::swap(ta, tb);
      e = 2 * i + 1;
    }
    if (ta > s0) {
      s0 = ta;
      edge = e;
    }
    s1 = std::min(s1, tb);
  }
  if (!(s0 < s1)) return false;
  if (r <= 0) return true;
  auto in_corner = [&](const Eigen::Vector2d& p, Eigen::Vector2d& c) {
    const bool cx = p.x() < r || p.x() > w - r, cy = p.y() < r || p.y() > h - r;
    if (!(cx && cy)) return false;
    c = Eigen::Vector2d(std::clamp(p.x(), r, w - r), std::clamp(p.y(), r, h - r));
    return (p - c).squaredNorm() > r * r;
  };
  auto circle_roots = [&](const Eigen::Vector2d& c, double& a, double& b) {
    const Eigen::Vector2d oc = o - c;
    const double A = d.squaredNorm(), B = oc.dot(d), C = oc.squaredNorm() - r * r;
    const double disc = B * B - A * C;
    if (!(disc >= 0) || A == 0) return false;
    const double sq = std::sqrt(disc);
    a = (-B - sq) / A;
    b = (-B + sq) / A;
    return true;
  };
  if (std::isfinite(s0)) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    if (in_corner(o + s0 * d, c)) {
      double a = 0, b = 0;
      if (!circle_roots(c, a, b) || a >= s1) return false;
      s0 = std::max(s0, a);
      edge = 4;
      corner_center = c;
    }
  } else if (d.squaredNorm() == 0) {  // line along the extrusion axis: a point test
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    return !in_corner(o, c);
  }
  if (std::isfinite(s1)) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    if (in_corner(o + s1 * d, c)) {
      double a = 0, b = 0;
      if (!circle_roots(c, a, b)) return false;
      s1 = std::min(s1, b);
    }
  }
  return s0 < s1;
}

// Ray–sphere: |o + t d − c|² = r² with |d| = 1 → t = −b ∓ √(b² − (|o−c|² − r²)), b = d·(o − c);
// oc = o − c and cc = |o−c|² − r² depend on the origin only and are computed once per scene.
bool sphere_entry(const Eigen::Vector3d& d, const Eigen::Vector3d& oc, double cc, double t_max,
                  double& t_hit) {
  const double b = d.dot(oc);
  const double disc = b * b - cc;
  if (!(disc >= 0)) return false;
  const double t = -b - std::sqrt(disc);
  if (!(t > kEps) || !(t < t_max)) return false;
  t_hit = t;
  return true;
}

// Cheap reject: can the ray reach the bounding sphere before t_max?
inline bool may_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c,
                    double r2, bool origin_inside, double t_max) {
  if (origin_inside) return true;
  const Eigen::Vector3d oc = c - o;
  const double tca = oc.dot(d);
  if (tca < 0) return false;
  const double d2 = oc.squaredNorm() - tca * tca;
  if (d2 > r2) return false;
  const double near = tca - std::sqrt(r2 - d2);
  return near < t_max;
}

Eigen::Vector3d stair_extent(const Staircase& s) {
  return {(s.steps - 1) * s.tread_m + s.top_depth_m, s.width_m, s.steps * s.rise_m};
}

// Chessboard print: white margin and squares, black squares where ⌊x/s⌋ + ⌊y/s⌋ is even (the
// outer top-left square, ⌊x/s⌋ = ⌊y/s⌋ = −1, is black, as in OpenCV's pattern).
constexpr double kBoardWhite = 0.92, kBoardBlack = 0.06, kBoardBack = 0.45;

}  // namespace

PreparedScene::PreparedScene(const Scene& scene, const Eigen::Vector3d& origin_world)
    : scene_(scene), origin_world_(origin_world) {
  light_world_ = scene.lighting.direction_to_light_world.normalized();
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector3d n =
        side == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    floor_light_[side] =
        scene.lighting.ambient + scene.lighting.diffuse * std::max(0.0, n.dot(light_world_));
  }
  if (scene.wall) {
    const Eigen::Vector3d n = scene.wall->normal_world.normalized();
    Eigen::Vector3d e1 = n.cross(Eigen::Vector3d::UnitZ());
    if (e1.norm() < 1e-6) e1 = n.cross(Eigen::Vector3d::UnitX());
    e1.normalize();
    const Eigen::Vector3d e2 = n.cross(e1);
    R_wall_world_.row(0) = e1.transpose();
    R_wall_world_.row(1) = e2.transpose();
    R_wall_world_.row(2) = n.transpose();
  }
  if (scene.wall) {
    wall_normal_world_ = R_wall_world_.row(2).transpose();
    wall_numerator_ = scene.wall->offset_m - wall_normal_world_.dot(origin_world);
  }
  for (const Sphere& s : scene.spheres) {
    const Eigen::Vector3d oc = origin_world - s.center_world;
    sphere_oc_.push_back(oc);
    sphere_cc_.push_back(oc.squaredNorm() - s.radius_m * s.radius_m);
  }
  auto bound = [&](const Eigen::Vector3d& c, double r) {
    return Bound{c, r * r, (origin_world - c).squaredNorm() <= r * r};
  };
  for (const Box& b : scene.boxes) {
    boxes_.push_back(make_frame(b.T_world_box, origin_world));
    box_bounds_.push_back(bound(b.T_world_box.translation(), 0.5 * b.size_m.norm() * (1 + 1e-9)));
  }
  for (const Staircase& s : scene.stairs) {
    stairs_.push_back(make_frame(s.T_world_stair, origin_world));
    const Eigen::Vector3d e = stair_extent(s);
    const Eigen::Vector3d c_local(0.5 * e.x(), 0, 0.5 * e.z());
    stair_bounds_.push_back(bound(s.T_world_stair * c_local, 0.5 * e.norm() * (1 + 1e-9)));
  }
  for (const Plate& p : scene.plates) {
    plates_.push_back(make_frame(p.T_world_plate, origin_world));
    const Eigen::Vector3d c_local(0.5 * p.width_m, 0.5 * p.height_m, -0.5 * p.thickness_m);
    const double r = 0.5 * Eigen::Vector3d(p.width_m, p.height_m, p.thickness_m).norm();
    plate_bounds_.push_back(bound(p.T_world_plate * c_local, r * (1 + 1e-9)));
  }
  for (const Chessboard& b : scene.chessboards) {
    chessboards_.push_back(make_frame(b.T_world_board, origin_world));
    const double x0 = -b.square_m - b.margin_m, x1 = b.cols * b.square_m + b.margin_m;
    const double y0 = -b.square_m - b.margin_m, y1 = b.rows * b.square_m + b.margin_m;
    const Eigen::Vector3d c_local(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0);
    const double r = 0.5 * std::hypot(x1 - x0, y1 - y0);
    board_bounds_.push_back(bound(b.T_world_board * c_local, r * (1 + 1e-9)));
  }
  object_bounds_ = box_bounds_;
  object_bounds_.insert(object_bounds_.end(), stair_bounds_.begin(), stair_bounds_.end());
  for (const Sphere& s : scene.spheres)
    object_bounds_.push_back(bound(s.center_world, s.radius_m * (1 + 1e-9)));
  object_bounds_.insert(object_bounds_.end(), plate_bounds_.begin(), plate_bounds_.end());
  object_bounds_.insert(object_bounds_.end(), board_bounds_.begin(), board_bounds_.end());
}

std::optional<Intersection> PreparedScene::intersect(const Eigen::Vector3d& d, double t_max) const {
  const NearestHit h = nearest(d, t_max);
  if (h.index < 0) return std::nullopt;
  return Intersection{h.t, h.kind, h.index, h.n_local, local_point(h.kind, h.index, h.t, d)};
}

PreparedScene::NearestHit PreparedScene::nearest(const Eigen::Vector3d& d, double t_max,
                                                 const std::uint8_t* active) const {
  const Eigen::Vector3d& o = origin_world_;
  double t_best = t_max;
  // Candidates only record (t, primitive, normal); the hit point in the primitive's frame is
  // recomputed for the winner alone (local_point()).
  PrimitiveKind best_kind = PrimitiveKind::floor;
  int best_index = -1;
  Eigen::Vector3d best_n = Eigen::Vector3d::Zero();
  auto take = [&](double t, PrimitiveKind kind, int index, const Eigen::Vector3d& n_local) {
    t_best = t;
    best_kind = kind;
    best_index = index;
    best_n = n_local;
  };

  // Floor z = 0: t = −o_z / d_z.
  if (scene_.floor.enabled && d.z() != 0.0) {
    const double t = -o.z() / d.z();
    if (t > kEps && t < t_best) take(t, PrimitiveKind::floor, 0, Eigen::Vector3d::UnitZ());
  }
  // Wall n·p = offset: t = (offset − n·o) / (n·d).
  if (scene_.wall) {
    const double nd = wall_normal_world_.dot(d);
    if (nd != 0.0) {
      const double t = wall_numerator_ / nd;
      if (t > kEps && t < t_best) take(t, PrimitiveKind::wall, 0, Eigen::Vector3d::UnitZ());
    }
  }
  // `active` (culling of a batch of rays, see shade_batch) skips objects none of them can reach.
  const std::uint8_t* const box_active = active;
  const std::uint8_t* const stair_active = active ? box_active + boxes_.size() : nullptr;
  const std::uint8_t* const sphere_active = active ? stair_active + stairs_.size() : nullptr;
  const std::uint8_t* const plate_active = active ? sphere_active + scene_.spheres.size() : nullptr;
  const std::uint8_t* const board_active = active ? plate_active + plates_.size() : nullptr;
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    if (box_active && !box_active[i]) continue;
    const Bound& b = box_bounds_[i];
    if (!may_hit(o, d, b.center_world, b.radius_sq, b.origin_inside, t_best)) continue;
    const LocalFrame& f = boxes_[i];
    const Eigen::Vector3d dl = f.R_local_world * d;
    const Eigen::Vector3d half = 0.5 * scene_.boxes[i].size_m;
    double t = 0;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    if (slab_entry(f.origin_local, dl, inverse_direction(dl), -half, half, t_best, t, n))
      take(t, PrimitiveKind::box, static_cast<int>(i), n);
  }
  // Staircase: the union of the step blocks x ∈ [i·tread, depth], |y| ≤ w/2, z ∈ [i·rise,
  // (i+1)·rise] (scene.hpp); they do not overlap, so the nearest block entry is the staircase's
  // entry.
  for (std::size_t i = 0; i < stairs_.size(); ++i) {
    if (stair_active && !stair_active[i]) continue;
    const Bound& b = stair_bounds_[i];
    if (!may_hit(o, d, b.center_world, b.radius_sq, b.origin_inside, t_best)) continue;
    const LocalFrame& f = stairs_[i];
    const Staircase& s = scene_.stairs[i];
    const Eigen::Vector3d dl = f.R_local_world * d;
    const Eigen::Vector3d inv = inverse_direction(dl);
    const double depth = stair_extent(s).x();
    if (!slab_overlaps(f.origin_local, dl, inv, Eigen::Vector3d(0, -0.5 * s.width_m, 0),
                       Eigen::Vector3d(depth, 0.5 * s.width_m, s.steps * s.rise_m), t_best))
      continue;
    for (int k = 0; k < s.steps; ++k) {
      const Eigen::Vector3d lo(k * s.tread_m, -0.5 * s.width_m, k * s.rise_m);
      const Eigen::Vector3d hi(depth, 0.5 * s.width_m, (k + 1) * s.rise_m);
      double t = 0;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      if (slab_entry(f.origin_local, dl, inv, lo, hi, t_best, t, n))
        take(t, PrimitiveKind::stair, static_cast<int>(i), n);
    }
  }
  for (std::size_t i = 0; i < scene_.spheres.size(); ++i) {
    if (sphere_active && !sphere_active[i]) continue;
    const Sphere& s = scene_.spheres[i];
    double t = 0;
    if (sphere_entry(d, sphere_oc_[i], sphere_cc_[i], t_best, t)) {
      take(t, PrimitiveKind::sphere, static_cast<int>(i),
           (o + t * d - s.center_world) / s.radius_m);
    }
  }
  // Plate: the rounded rectangle [0, w] × [0, h] (corner radius r) extruded over z ∈ [−thickness,
  // 0].
  for (std::size_t i = 0; i < plates_.size(); ++i) {
    if (plate_active && !plate_active[i]) continue;
    const Bound& b = plate_bounds_[i];
    if (!may_hit(o, d, b.center_world, b.radius_sq, b.origin_inside, t_best)) continue;
    const LocalFrame& f = plates_[i];
    const Plate& p = scene_.plates[i];
    const Eigen::Vector3d dl = f.R_local_world * d;
    const Eigen::Vector3d& ol = f.origin_local;
    // z-slab
    double tz0 = 0, tz1 = 0;
    if (dl.z() == 0.0) {
      if (ol.z() > 0 || ol.z() < -p.thickness_m) continue;
      tz0 = -kInf;
      tz1 = kInf;
    } else {
      tz0 = (0.0 - ol.z()) / dl.z();
      tz1 = (-p.thickness_m - ol.z()) / dl.z();
      if (tz0 > tz1) std::swap(tz0, tz1);
    }
    double s0 = 0, s1 = 0;
    int edge = -1;
    Eigen::Vector2d cc = Eigen::Vector2d::Zero();
    const double r = std::min({p.corner_radius_m, 0.5 * p.width_m, 0.5 * p.height_m});
    if (!rounded_rect_interval(ol.head<2>(), dl.head<2>(), p.width_m, p.height_m, r, s0, s1, edge,
                               cc))
      continue;
    const double t_in = std::max(tz0, s0), t_out = std::min(tz1, s1);
    if (!(t_in < t_out) || !(t_in > kEps) || !(t_in < t_best)) continue;
    const Eigen::Vector3d pl = ol + t_in * dl;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    if (tz0 >= s0) {
      n = Eigen::Vector3d(0, 0, dl.z() < 0 ? 1.0 : -1.0);
    } else if (edge >= 4) {
      n << (pl.head<2>() - cc).normalized(), 0;
    } else {
      static const Eigen::Vector3d edge_normals[4] = {
          -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(),
          Eigen::Vector3d::UnitY()};
      n = edge_normals[edge];
    }
    take(t_in, PrimitiveKind::plate, static_cast<int>(i), n);
  }
  // Chessboard: the plane z = 0 of the board frame within the board's outline.
  for (std::size_t i = 0; i < chessboards_.size(); ++i) {
    if (board_active && !board_active[i]) continue;
    const Bound& b = board_bounds_[i];
    if (!may_hit(o, d, b.center_world, b.radius_sq, b.origin_inside, t_best)) continue;
    const LocalFrame& f = chessboards_[i];
    const Chessboard& cb = scene_.chessboards[i];
    const Eigen::Vector3d dl = f.R_local_world * d;
    if (dl.z() == 0.0) continue;
    const double t = -f.origin_local.z() / dl.z();
    if (!(t > kEps) || !(t < t_best)) continue;
    const Eigen::Vector3d pl = f.origin_local + t * dl;
    const double x0 = -cb.square_m - cb.margin_m, x1 = cb.cols * cb.square_m + cb.margin_m;
    const double y0 = -cb.square_m - cb.margin_m, y1 = cb.rows * cb.square_m + cb.margin_m;
    if (pl.x() < x0 || pl.x() > x1 || pl.y() < y0 || pl.y() > y1) continue;
    take(t, PrimitiveKind::chessboard, static_cast<int>(i), Eigen::Vector3d(0, 0, -1));
  }
  return NearestHit{t_best, best_kind, best_index, best_n};
}

Eigen::Vector3d PreparedScene::local_point(PrimitiveKind kind, int index, double t,
                                           const Eigen::Vector3d& d) const {
  const Eigen::Vector3d p_world = origin_world_ + t * d;
  const auto i = static_cast<std::size_t>(index);
  auto in_frame = [&](const LocalFrame& f) {
    return Eigen::Vector3d(f.origin_local + t * (f.R_local_world * d));
  };
  switch (kind) {
    case PrimitiveKind::floor:
      return p_world;
    case PrimitiveKind::wall: {
      Eigen::Vector3d p = R_wall_world_ * p_world;
      p.z() -= scene_.wall->offset_m;
      return p;
    }
    case PrimitiveKind::box:
      return in_frame(boxes_[i]);
    case PrimitiveKind::stair:
      return in_frame(stairs_[i]);
    case PrimitiveKind::sphere:
      return p_world - scene_.spheres[i].center_world;
    case PrimitiveKind::plate:
      return in_frame(plates_[i]);
    case PrimitiveKind::chessboard: {
      Eigen::Vector3d p = in_frame(chessboards_[i]);
      p.z() = 0;
      return p;
    }
  }
  return p_world;
}

void PreparedScene::describe(const Intersection& x, const Eigen::Vector3d& d,
                             Eigen::Vector3d& normal_world, Eigen::Vector3d& albedo,
                             ShadeCache* cache) const {
  switch (x.kind) {
    case PrimitiveKind::floor:
      normal_world = Eigen::Vector3d::UnitZ();
      albedo = textured_albedo(scene_.floor.material, x.p_local, x.n_local,
                               cache ? &cache->floor : nullptr);
      break;
    case PrimitiveKind::wall:
      normal_world = R_wall_world_.row(2).transpose();
      albedo = textured_albedo(scene_.wall->material, x.p_local, x.n_local,
                               cache ? &cache->wall : nullptr);
      break;
    case PrimitiveKind::box:
      normal_world = boxes_[static_cast<std::size_t>(x.index)].R_world_local * x.n_local;
      albedo = textured_albedo(scene_.boxes[static_cast<std::size_t>(x.index)].material, x.p_local,
                               x.n_local, nullptr);
      break;
    case PrimitiveKind::stair:
      normal_world = stairs_[static_cast<std::size_t>(x.index)].R_world_local * x.n_local;
      albedo = textured_albedo(scene_.stairs[static_cast<std::size_t>(x.index)].material, x.p_local,
                               x.n_local, nullptr);
      break;
    case PrimitiveKind::sphere:
      normal_world = x.n_local;
      albedo = textured_albedo(scene_.spheres[static_cast<std::size_t>(x.index)].material,
                               x.p_local, x.n_local, nullptr);
      break;
    case PrimitiveKind::plate: {
      const Plate& p = scene_.plates[static_cast<std::size_t>(x.index)];
      normal_world = plates_[static_cast<std::size_t>(x.index)].R_world_local * x.n_local;
      albedo = textured_albedo(p.material, x.p_local, x.n_local, nullptr);
      if (x.n_local.z() > 0.5) {  // the front face (z = 0): printed marks
        for (const XCornerMark& m : p.marks) {
          const double dx = x.p_local.x() - m.center_m.x(), dy = x.p_local.y() - m.center_m.y();
          if (std::abs(dx) >= m.square_m || std::abs(dy) >= m.square_m) continue;
          albedo = Eigen::Vector3d::Constant((dx > 0) == (dy > 0) ? m.light_albedo : m.dark_albedo);
          break;
        }
      }
      break;
    }
    case PrimitiveKind::chessboard: {
      const LocalFrame& f = chessboards_[static_cast<std::size_t>(x.index)];
      const Chessboard& cb = scene_.chessboards[static_cast<std::size_t>(x.index)];
      normal_world = f.R_world_local * x.n_local;
      double a = kBoardWhite;
      if (normal_world.dot(d) > 0) {
        a = kBoardBack;  // seen from behind
      } else {
        const double ix = std::floor(x.p_local.x() / cb.square_m),
                     iy = std::floor(x.p_local.y() / cb.square_m);
        const bool inside = ix >= -1 && ix <= cb.cols - 1 && iy >= -1 && iy <= cb.rows - 1;
        if (inside && (static_cast<long long>(ix + iy) % 2 == 0)) a = kBoardBlack;
      }
      albedo = Eigen::Vector3d::Constant(a);
      break;
    }
  }
  if (normal_world.dot(d) > 0) normal_world = -normal_world;  // two-sided surfaces face the viewer
}

Eigen::Vector3d PreparedScene::shade(const Eigen::Vector3d& d, ShadeCache* cache) const {
  const auto x = intersect(d);
  if (!x) return scene_.background_rgb;
  return shade_hit(*x, d, cache);
}

Eigen::Vector3d PreparedScene::shade_hit(const Intersection& x, const Eigen::Vector3d& d,
                                         ShadeCache* cache) const {
  Eigen::Vector3d n, albedo;
  describe(x, d, n, albedo, cache);
  const double lambert = std::max(0.0, n.dot(light_world_));
  return albedo * (scene_.lighting.ambient + scene_.lighting.diffuse * lambert);
}

void PreparedScene::shade_batch(const Eigen::Vector3d* d, std::size_t count, Eigen::Vector3d* rgb,
                                ShadeCache& cache, const RayCone* cone) const {
  // Culling: a ray within angle α of the cone axis a can reach a bounding sphere (centre c, radius
  // r, seen from the origin at distance L > r under the half-angle β = asin(r/L)) only if the angle
  // θ between a and c − o is at most α + β. The 1e-9 rad margin covers the rounding of the angles;
  // a culled object is one every ray would miss, so the image is the same as without culling.
  const std::uint8_t* active = nullptr;
  bool any_object = !object_bounds_.empty();
  if (cone && any_object) {
    cache.active.assign(object_bounds_.size(), 1);
    any_object = false;
    for (std::size_t k = 0; k < object_bounds_.size(); ++k) {
      const Bound& b = object_bounds_[k];
      if (b.origin_inside) {
        any_object = true;
        continue;
      }
      const Eigen::Vector3d v = b.center_world - origin_world_;
      const double L = v.norm(), r = std::sqrt(b.radius_sq);
      const double theta = std::acos(std::clamp(cone->axis_world.dot(v) / L, -1.0, 1.0));
      const double beta = std::asin(std::min(1.0, r / L));
      const bool reach = theta <= cone->half_angle_rad + beta + 1e-9;
      cache.active[k] = reach ? 1 : 0;
      any_object = any_object || reach;
    }
    active = cache.active.data();
  }
  cache.hits.resize(count);
  cache.floor_samples.clear();
  // Each sample's hit: kept, and shaded now unless it is the floor (shaded in a batch later).
  auto record = [&](std::size_t i, const NearestHit& h) {
    cache.hits[i] = h;
    if (h.index < 0) {
      rgb[i] = scene_.background_rgb;
    } else if (h.kind == PrimitiveKind::floor) {
      cache.floor_samples.push_back(static_cast<std::uint32_t>(i));
    } else {
      const Intersection x{h.t, h.kind, h.index, h.n_local,
                           local_point(h.kind, h.index, h.t, d[i])};
      rgb[i] = shade_hit(x, d[i], &cache);
    }
  };
  if (!any_object) {
    // Floor and wall only: nearest() inlined for them (the same arithmetic and comparisons).
    const bool floor_on = scene_.floor.enabled, wall_on = scene_.wall.has_value();
    const double oz = origin_world_.z();
    for (std::size_t i = 0; i < count; ++i) {
      NearestHit h;
      double t_best = 1e30;
      if (floor_on && d[i].z() != 0.0) {
        const double t = -oz / d[i].z();
        if (t > kEps && t < t_best) {
          t_best = t;
          h.index = 0;
        }
      }
      if (wall_on) {
        const double nd = wall_normal_world_.dot(d[i]);
        if (nd != 0.0) {
          const double t = wall_numerator_ / nd;
          if (t > kEps && t < t_best) {
            t_best = t;
            h.index = 0;
            h.kind = PrimitiveKind::wall;
          }
        }
      }
      h.t = t_best;
      h.n_local = Eigen::Vector3d::UnitZ();
      record(i, h);
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const NearestHit h = nearest(d[i], 1e30, active);
      record(i, h);
    }
  }
  // Floor hits in a tight loop of their own (the renderer's bulk): the same arithmetic as
  // describe() + shade_hit() for the floor, whose normal is +z turned toward the viewer, so the
  // Lambert term takes one of two precomputed values.
  const Material& m = scene_.floor.material;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (const std::uint32_t i : cache.floor_samples) {
    const Eigen::Vector3d p = origin_world_ + cache.hits[i].t * d[i];
    const Eigen::Vector3d albedo = textured_albedo(m, p, up, &cache.floor);
    rgb[i] = albedo * floor_light_[d[i].z() > 0 ? 1 : 0];
  }
}

std::optional<RayHit> PreparedScene::hit(const Eigen::Vector3d& d) const {
  const auto x = intersect(d);
  if (!x) return std::nullopt;
  RayHit h;
  h.distance_m = x->t;
  h.point_world = origin_world_ + x->t * d;
  describe(*x, d, h.normal_world, h.albedo_rgb, nullptr);
  return h;
}

}  // namespace stereoguide::sim::detail
