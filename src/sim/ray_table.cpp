#include "ray_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <list>
#include <mutex>

#include "stereoguide/sim/renderer.hpp"

namespace stereoguide::sim {
namespace detail {

namespace {

struct CameraKey {
  double fx, fy, cx, cy;
  std::array<double, 8> dist;
  int model, width, height, supersample;
  bool operator==(const CameraKey& o) const {
    return fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy && dist == o.dist &&
           model == o.model && width == o.width && height == o.height &&
           supersample == o.supersample;
  }
};

CameraKey key_of(const BrownCamera& c, int n) {
  return {c.fx, c.fy, c.cx, c.cy, c.dist, static_cast<int>(c.model), c.width, c.height, n};
}

std::size_t bytes_of(const RayTable& t) {
  return t.direction_camera.size() * (sizeof(Eigen::Vector3f) + 1) +
         t.cones.size() * sizeof(RayTable::Cone);
}

// The cones of a table's row segments: axis = normalised sum of the rays (as the renderer reads
// them: float to double), half-angle = acos of the smallest cosine to it, plus a margin for acos's
// rounding.
void compute_cones(RayTable& table) {
  const int n = table.supersample, nn = n * n, w = table.region.width;
  table.cones_per_row = (w + RayTable::kConeWidth - 1) / RayTable::kConeWidth;
  table.cones.assign(
      static_cast<std::size_t>(table.cones_per_row) * static_cast<std::size_t>(table.region.height),
      {});
  for (int v = 0; v < table.region.height; ++v) {
    for (int c = 0; c < table.cones_per_row; ++c) {
      const int u0 = c * RayTable::kConeWidth, u1 = std::min(w, u0 + RayTable::kConeWidth);
      const std::size_t k0 = (static_cast<std::size_t>(v) * static_cast<std::size_t>(w) +
                              static_cast<std::size_t>(u0)) *
                             static_cast<std::size_t>(nn);
      const std::size_t k1 = k0 + static_cast<std::size_t>(u1 - u0) * static_cast<std::size_t>(nn);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (std::size_t k = k0; k < k1; ++k)
        if (table.valid[k]) sum += table.direction_camera[k].cast<double>();
      RayTable::Cone& cone =
          table.cones[static_cast<std::size_t>(v) * static_cast<std::size_t>(table.cones_per_row) +
                      static_cast<std::size_t>(c)];
      if (!(sum.norm() > 0)) continue;
      cone.axis_camera = sum.normalized();
      double min_cos = 1.0;
      for (std::size_t k = k0; k < k1; ++k) {
        if (!table.valid[k]) continue;
        const Eigen::Vector3d d = table.direction_camera[k].cast<double>();
        min_cos = std::min(min_cos, cone.axis_camera.dot(d) / d.norm());
      }
      cone.half_angle_rad = std::acos(std::clamp(min_cos, -1.0, 1.0)) + 1e-9;
    }
  }
}

// Budget for all cached tables; one 640×480 table at 2×2 takes 15 MB.
constexpr std::size_t kCacheBudgetBytes = std::size_t{384} << 20;

struct Cache {
  std::mutex mutex;
  std::list<std::pair<CameraKey, std::shared_ptr<const RayTable>>> entries;  // most recent first
  std::size_t bytes = 0;
};

Cache& cache() {
  static Cache c;
  return c;
}

}  // namespace

namespace {

std::shared_ptr<const RayTable> build_ray_table(const BrownCamera& camera, int n,
                                                const cv::Rect& region) {
  auto table = std::make_shared<RayTable>();
  table->region = region;
  table->supersample = n;
  const std::size_t count =
      static_cast<std::size_t>(region.area()) * static_cast<std::size_t>(n * n);
  table->direction_camera.resize(count);
  table->valid.assign(count, 0);
  std::size_t k = 0;
  for (int v = region.y; v < region.y + region.height; ++v) {
    for (int u = region.x; u < region.x + region.width; ++u) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j, ++k) {
          const Eigen::Vector2d q(u + (j * n + i + 0.5) / (n * n) - 0.5,
                                  v + (i * n + j + 0.5) / (n * n) - 0.5);
          const auto ray = camera.unproject(q);
          if (!ray) {
            table->direction_camera[k].setZero();
            continue;
          }
          table->direction_camera[k] = ray->normalized().cast<float>();
          table->valid[k] = 1;
        }
      }
    }
  }
  compute_cones(*table);
  return table;
}

// Small-ROI tables of recent (camera, region) pairs. A tracker re-renders the same patch rectangle
// from the same camera many times (the frames of one measurement, a static target between
// measurements) while the camera's zoom keeps it out of the full-image cache; undistorting the
// patch's samples again was 72 % of a rendered hand-eye trial (docs/results/handeye.md). The cached
// table is the one build_ray_table computes, so renders are byte-identical with or without it.
struct RoiKey {
  CameraKey camera;
  int x, y, width, height;
  bool operator==(const RoiKey& o) const {
    return camera == o.camera && x == o.x && y == o.y && width == o.width && height == o.height;
  }
};

constexpr std::size_t kRoiCacheEntries = 96;  // ≈ 28 MB of 37 × 37 px tables at 4 × 4 samples

struct RoiCache {
  std::mutex mutex;
  std::list<std::pair<RoiKey, std::shared_ptr<const RayTable>>> entries;  // most recent first
};

RoiCache& roi_cache() {
  static RoiCache c;
  return c;
}

}  // namespace

std::shared_ptr<const RayTable> compute_ray_table(const BrownCamera& camera, int n,
                                                  const cv::Rect& region) {
  const RoiKey key{key_of(camera, n), region.x, region.y, region.width, region.height};
  RoiCache& c = roi_cache();
  {
    std::lock_guard lock(c.mutex);
    for (auto it = c.entries.begin(); it != c.entries.end(); ++it) {
      if (it->first == key) {
        c.entries.splice(c.entries.begin(), c.entries, it);
        return c.entries.front().second;
      }
    }
  }
  // Computed outside the lock (another thread may compute the same table; both are identical).
  auto table = build_ray_table(camera, n, region);
  std::lock_guard lock(c.mutex);
  c.entries.emplace_front(key, table);
  if (c.entries.size() > kRoiCacheEntries) c.entries.pop_back();
  return table;
}

std::shared_ptr<const RayTable> find_cached_ray_table(const BrownCamera& camera, int n) {
  const CameraKey key = key_of(camera, n);
  Cache& c = cache();
  std::lock_guard lock(c.mutex);
  for (auto it = c.entries.begin(); it != c.entries.end(); ++it) {
    if (it->first == key) {
      c.entries.splice(c.entries.begin(), c.entries, it);
      return c.entries.front().second;
    }
  }
  return nullptr;
}

std::shared_ptr<const RayTable> cached_ray_table(const BrownCamera& camera, int n) {
  if (auto t = find_cached_ray_table(camera, n)) return t;
  // Computed outside the lock: two threads may both compute the same table; one is kept.
  auto table = build_ray_table(camera, n, cv::Rect(0, 0, camera.width, camera.height));
  const std::size_t bytes = bytes_of(*table);
  if (bytes > kCacheBudgetBytes / 2) return table;  // too large to keep (very high supersampling)
  const CameraKey key = key_of(camera, n);
  Cache& c = cache();
  std::lock_guard lock(c.mutex);
  for (const auto& e : c.entries)
    if (e.first == key) return e.second;
  c.entries.emplace_front(key, table);
  c.bytes += bytes;
  while (c.bytes > kCacheBudgetBytes && c.entries.size() > 1) {
    c.bytes -= bytes_of(*c.entries.back().second);
    c.entries.pop_back();
  }
  return table;
}

}  // namespace detail

void clear_ray_table_cache() {
  {
    auto& c = detail::cache();
    std::lock_guard lock(c.mutex);
    c.entries.clear();
    c.bytes = 0;
  }
  auto& r = detail::roi_cache();
  std::lock_guard lock(r.mutex);
  r.entries.clear();
}

std::size_t ray_table_cache_entries() {
  auto& c = detail::cache();
  std::lock_guard lock(c.mutex);
  return c.entries.size();
}

}  // namespace stereoguide::sim
