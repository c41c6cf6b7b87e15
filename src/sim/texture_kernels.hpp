#pragma once
// Internal to sim: the procedural textures as inline kernels, shared by the public functions of
// procedural_texture.hpp and the renderer's inner loop (which calls them once per ray sample, so
// a call across translation units or a re-hash of the same lattice cell is measurable; issue 2).
// The arithmetic is the one documented in procedural_texture.hpp, operation for operation, so the
// cached and the uncached paths return bit-identical values.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "stereoguide/sim/scene.hpp"

namespace stereoguide::sim::detail {

// 32-bit integer hash (a murmur3-style finaliser over the lattice coordinates), mapped to [0, 1).
inline double lattice_value(std::int64_t ix, std::int64_t iy, unsigned octave) {
  std::uint32_t h = static_cast<std::uint32_t>(ix) * 0x8da6b343u ^
                    static_cast<std::uint32_t>(iy) * 0xd8163841u ^ (octave + 1u) * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return static_cast<double>(h) * (1.0 / 4294967296.0);
}

inline double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

// floor by truncation and correction: std::floor is a library call without SSE4.1.
inline std::int64_t fast_floor(double x) {
  const auto i = static_cast<std::int64_t>(x);
  return x < static_cast<double>(i) ? i - 1 : i;
}

// The four lattice values of the last cell looked up. Neighbouring samples of a render (the n × n
// samples of a pixel, the next pixels of a row) mostly fall in the same cell, so the hashes are
// reused; the values are those of lattice_value, so the result does not depend on the cache.
struct LatticeCell {
  std::int64_t ix = 0, iy = 0;
  bool valid = false;
  double v00 = 0, v10 = 0, v01 = 0, v11 = 0;
};

inline double value_noise(double px, double py, unsigned octave, LatticeCell* cell) {
  const std::int64_t ix = fast_floor(px), iy = fast_floor(py);
  const double tx = fade(px - static_cast<double>(ix)), ty = fade(py - static_cast<double>(iy));
  double v00, v10, v01, v11;
  if (cell && cell->valid && cell->ix == ix && cell->iy == iy) {
    v00 = cell->v00;
    v10 = cell->v10;
    v01 = cell->v01;
    v11 = cell->v11;
  } else {
    v00 = lattice_value(ix, iy, octave);
    v10 = lattice_value(ix + 1, iy, octave);
    v01 = lattice_value(ix, iy + 1, octave);
    v11 = lattice_value(ix + 1, iy + 1, octave);
    if (cell) *cell = LatticeCell{ix, iy, true, v00, v10, v01, v11};
  }
  const double a = v00 + (v10 - v00) * tx;
  const double b = v01 + (v11 - v01) * tx;
  return a + (b - a) * ty;
}

// One cell per octave of fractal_noise.
struct NoiseCache {
  LatticeCell octave[2];
};

inline double fractal_noise(double x_m, double y_m, double scale_m, NoiseCache* cache) {
  const double inv = 1.0 / scale_m;
  const double px = x_m * inv, py = y_m * inv;
  return 0.65 * value_noise(px, py, 0, cache ? &cache->octave[0] : nullptr) +
         0.35 *
             value_noise(2.0 * px + 17.31, 2.0 * py + 5.77, 1, cache ? &cache->octave[1] : nullptr);
}

inline Eigen::Vector2d texture_coordinates(const Eigen::Vector3d& p_local,
                                           const Eigen::Vector3d& n_local) {
  const Eigen::Vector3d a = n_local.cwiseAbs();
  if (a.z() >= a.x() && a.z() >= a.y()) return {p_local.x(), p_local.y()};
  if (a.y() >= a.x()) return {p_local.x(), p_local.z()};
  return {p_local.y(), p_local.z()};
}

// The albedo factor of a material at texture coordinates uv (metres): 1 for solid.
inline double texture_factor(const Material& material, const Eigen::Vector2d& uv_m,
                             NoiseCache* cache) {
  switch (material.texture) {
    case Texture::solid:
      return 1.0;
    case Texture::checker: {
      const Eigen::Vector2d uv = uv_m / material.texture_scale_m;
      const auto parity = static_cast<std::int64_t>(std::floor(uv.x())) +
                          static_cast<std::int64_t>(std::floor(uv.y()));
      return (parity & 1) ? 1.0 - material.texture_contrast : 1.0 + material.texture_contrast;
    }
    case Texture::noise: {
      const double n = fractal_noise(uv_m.x(), uv_m.y(), material.texture_scale_m, cache);
      return 1.0 + 2.0 * material.texture_contrast * (n - 0.5);
    }
  }
  return 1.0;
}

inline Eigen::Vector3d textured_albedo(const Material& material, const Eigen::Vector3d& p_local,
                                       const Eigen::Vector3d& n_local, NoiseCache* cache) {
  if (material.texture == Texture::solid) return material.albedo_rgb;
  const double factor = texture_factor(material, texture_coordinates(p_local, n_local), cache);
  return (material.albedo_rgb * factor).cwiseMax(0.0).cwiseMin(1.0);
}

}  // namespace stereoguide::sim::detail
