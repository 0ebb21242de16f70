#pragma once
// The memory-budget check behind check_memory() (scene_loader.hpp), with the particle count
// given instead of counted, so that it can be tested without generating particles.
#include <cstddef>
#include <string>

#include "sph/scene/scene.hpp"

namespace sph {

/// Throws SceneError (key numerics.particle_spacing_m, naming domain.bed_size_m too) when
/// particle_count * bytes_per_particle > available_bytes. The message gives the count, both
/// sizes in GiB, the engine, and the particle spacing that would fit: particle counts scale
/// as dp^-3, so dp * cbrt(estimate / available).
void check_memory_for_count(const Scene& scene, std::size_t particle_count, double bytes_per_particle,
                            double available_bytes, const std::string& engine_name);

}  // namespace sph
