#include "stereoguide/sim/procedural_texture.hpp"

#include "texture_kernels.hpp"

namespace stereoguide::sim {

// The kernels live in texture_kernels.hpp so the renderer's inner loop can inline them (and reuse
// lattice hashes between neighbouring samples); these are the uncached entry points.

double value_noise(const Eigen::Vector2d& p, unsigned octave) {
  return detail::value_noise(p.x(), p.y(), octave, nullptr);
}

double fractal_noise(const Eigen::Vector2d& p_m, double scale_m) {
  return detail::fractal_noise(p_m.x(), p_m.y(), scale_m, nullptr);
}

Eigen::Vector2d texture_coordinates(const Eigen::Vector3d& p_local,
                                    const Eigen::Vector3d& n_local) {
  return detail::texture_coordinates(p_local, n_local);
}

Eigen::Vector3d textured_albedo(const Material& material, const Eigen::Vector3d& p_local,
                                const Eigen::Vector3d& n_local) {
  return detail::textured_albedo(material, p_local, n_local, nullptr);
}

}  // namespace stereoguide::sim
