#pragma once
// Initial particle placement (lattice soil bed, fixed wall layers, body shells) and the
// geostatic initial stress. Deterministic: the same scene always gives the same particles
// in the same order (soil, then walls, then bodies in scene order).
#include <cstddef>
#include <vector>

#include "sph/particles/particle_set.hpp"
#include "sph/scene/scene.hpp"

namespace sph {

struct ParticleCounts {
  std::size_t soil = 0, wall = 0, body = 0;
  std::vector<std::size_t> per_body;
  std::size_t total() const { return soil + wall + body; }
};

/// The most particles a scene may need: the GPU engine indexes particles (sort order, tags) with
/// 32-bit integers, and no machine holds more in memory (2^31 - 1 x 160 bytes = 320 GiB).
/// Validation refuses larger scenes (scene_validate.cpp).
inline constexpr double kMaxParticleCount = 2147483647.0;

/// Counts without allocating particle storage (used by validation's memory estimate). Throws
/// std::overflow_error for a scene whose particle_count_bound() is over kMaxParticleCount
/// (validation refuses those first).
ParticleCounts count_particles(const Scene& scene);

/// The particle count computed in floating point: the bed lattice and its wall layers exactly,
/// the bodies by the lattice points their loops visit (at least their particle count). It
/// cannot wrap around however small the spacing, and costs nothing to compute.
double particle_count_bound(const Scene& scene);

/// Generates the initial particles. Soil and walls carry the geostatic stress
/// sigma_zz = -rho0 g (z_surface - z), sigma_xx = sigma_yy = K0 sigma_zz; bodies start stress-free.
ParticleSet generate_particles(const Scene& scene);

}  // namespace sph
