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

/// Counts without allocating particle storage (used by validation's memory estimate).
ParticleCounts count_particles(const Scene& scene);

/// Generates the initial particles. Soil and walls carry the geostatic stress
/// sigma_zz = -rho0 g (z_surface - z), sigma_xx = sigma_yy = K0 sigma_zz; bodies start stress-free.
ParticleSet generate_particles(const Scene& scene);

}  // namespace sph
