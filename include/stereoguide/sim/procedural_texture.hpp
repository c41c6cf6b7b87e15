#pragma once
// Procedural surface textures of the simulator (stereo matching needs texture on the floor and the
// walls; painted faces stay solid as in paper A). Every texture is a pure function of the surface
// point in the primitive's own frame, so it is identical in both views and for every seed.
#include <Eigen/Core>

#include "stereoguide/sim/scene.hpp"

namespace stereoguide::sim {

// Smooth 2-D value noise in [0, 1]: lattice values from an integer hash at unit spacing, blended
// with the quintic fade 6t⁵ − 15t⁴ + 10t³ (C² continuous, so no lattice edges show in the image).
// `octave` selects an independent lattice.
double value_noise(const Eigen::Vector2d& p, unsigned octave = 0);

// Two octaves (scale s and s/2, weights 0.65 / 0.35) of value noise at coordinates p / scale_m.
double fractal_noise(const Eigen::Vector2d& p_m, double scale_m);

// The 2-D texture coordinates of a surface point: its local coordinates projected along the
// dominant axis of the local normal (planes get their own in-plane coordinates; a face of a box
// gets the two coordinates that vary over it).
Eigen::Vector2d texture_coordinates(const Eigen::Vector3d& p_local, const Eigen::Vector3d& n_local);

// Albedo of `material` at a surface point (local frame of the primitive):
//   solid:   albedo
//   checker: albedo · (1 ± contrast) by the parity of ⌊u/s⌋ + ⌊v/s⌋
//   noise:   albedo · (1 + 2·contrast·(fractal_noise − ½))
// clamped to [0, 1] per channel.
Eigen::Vector3d textured_albedo(const Material& material, const Eigen::Vector3d& p_local,
                                const Eigen::Vector3d& n_local);

}  // namespace stereoguide::sim
