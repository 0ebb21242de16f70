#pragma once
// A run's particle fields in generation-id order, relative to its initial particles: what the
// GPU-against-CPU and restart comparisons put side by side.
#include <cstddef>
#include <vector>

#include "sph/particles/particle_set.hpp"

namespace sph::test {

/// Displacement (3 per particle), velocity (3) and stress (6: xx yy zz xy yz xz), indexed by id.
struct ParticleFields {
  std::vector<double> displacement, velocity, stress;
};

inline ParticleFields fields_by_id(const ParticleSet& p, const ParticleSet& initial) {
  const std::size_t n = p.size();
  ParticleFields f;
  f.displacement.assign(3 * n, 0);
  f.velocity.assign(3 * n, 0);
  f.stress.assign(6 * n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(p.id[k]);
    f.displacement[3 * i] = p.x[k] - initial.x[i];
    f.displacement[3 * i + 1] = p.y[k] - initial.y[i];
    f.displacement[3 * i + 2] = p.z[k] - initial.z[i];
    f.velocity[3 * i] = p.vx[k];
    f.velocity[3 * i + 1] = p.vy[k];
    f.velocity[3 * i + 2] = p.vz[k];
    const double s[6] = {p.sxx[k], p.syy[k], p.szz[k], p.sxy[k], p.syz[k], p.sxz[k]};
    for (int c = 0; c < 6; ++c) f.stress[6 * i + c] = s[c];
  }
  return f;
}

}  // namespace sph::test
