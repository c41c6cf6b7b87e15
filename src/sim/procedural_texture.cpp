#include "stereoguide/sim/procedural_texture.hpp"

#include <cmath>
#include <cstdint>

namespace stereoguide::sim {

namespace {

// 32-bit integer hash (a murmur3-style finaliser over the lattice coordinates), mapped to [0, 1).
inline double lattice_value(std::int64_t ix, std::int64_t iy, unsigned octave) {
  std::uint32_t h = static_cast<std::uint32_t>(ix) * 0x8da6b343u ^ static_cast<std::uint32_t>(iy) * 0xd8163841u ^
                    (octave + 1u) * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return static_cast<double>(h) * (1.0 / 4294967296.0);
}

inline double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

}  // namespace

double value_noise(const Eigen::Vector2d& p, unsigned octave) {
  // floor by truncation and correction: std::floor is a library call without SSE4.1, and this is
  // the renderer's hottest function (textured floors fill most of the image).
  auto fast_floor = [](double x) {
    const auto i = static_cast<std::int64_t>(x);
    return x < static_cast<double>(i) ? i - 1 : i;
  };
  const std::int64_t ix = fast_floor(p.x()), iy = fast_floor(p.y());
  const double tx = fade(p.x() - static_cast<double>(ix)), ty = fade(p.y() - static_cast<double>(iy));
  const double v00 = lattice_value(ix, iy, octave), v10 = lattice_value(ix + 1, iy, octave);
  const double v01 = lattice_value(ix, iy + 1, octave), v11 = lattice_value(ix + 1, iy + 1, octave);
  const double a = v00 + (v10 - v00) * tx;
  const double b = v01 + (v11 - v01) * tx;
  return a + (b - a) * ty;
}

double fractal_noise(const Eigen::Vector2d& p_m, double scale_m) {
  const Eigen::Vector2d p = p_m / scale_m;
  return 0.65 * value_noise(p, 0) + 0.35 * value_noise(2.0 * p + Eigen::Vector2d(17.31, 5.77), 1);
}

Eigen::Vector2d texture_coordinates(const Eigen::Vector3d& p_local, const Eigen::Vector3d& n_local) {
  const Eigen::Vector3d a = n_local.cwiseAbs();
  if (a.z() >= a.x() && a.z() >= a.y()) return {p_local.x(), p_local.y()};
  if (a.y() >= a.x()) return {p_local.x(), p_local.z()};
  return {p_local.y(), p_local.z()};
}

Eigen::Vector3d textured_albedo(const Material& material, const Eigen::Vector3d& p_local,
                                const Eigen::Vector3d& n_local) {
  double factor = 1.0;
  switch (material.texture) {
    case Texture::solid:
      return material.albedo_rgb;
    case Texture::checker: {
      const Eigen::Vector2d uv = texture_coordinates(p_local, n_local) / material.texture_scale_m;
      const auto parity = static_cast<std::int64_t>(std::floor(uv.x())) + static_cast<std::int64_t>(std::floor(uv.y()));
      factor = (parity & 1) ? 1.0 - material.texture_contrast : 1.0 + material.texture_contrast;
      break;
    }
    case Texture::noise: {
      const double n = fractal_noise(texture_coordinates(p_local, n_local), material.texture_scale_m);
      factor = 1.0 + 2.0 * material.texture_contrast * (n - 0.5);
      break;
    }
  }
  return (material.albedo_rgb * factor).cwiseMax(0.0).cwiseMin(1.0);
}

}  // namespace stereoguide::sim
