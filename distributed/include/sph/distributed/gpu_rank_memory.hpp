#pragma once
// GPU memory of `sph-mpi --engine gpu` (issue 15, item 7): the ranks that share a device hold
// their slabs on it together, so a run that cannot fit is refused up front (exit 2, naming the
// scene keys) instead of aborting in cudaMalloc. Host memory is checked separately.
#include "sph/scene/scene.hpp"
#include "sph/solver/gpu_engine.hpp"

namespace sph::distributed {

/// Throws SceneError (check_memory's message) unless the slabs of `ranks_on_device` of the run's
/// `ranks` ranks, each about 1.5 / ranks of the scene's particles (its slab, halo and imbalance),
/// fit 90 % of `device_free_bytes` at gpu_bytes_per_particle(precision). device_free_bytes <= 0
/// (unknown): no check.
void check_gpu_rank_memory(const Scene& scene, int ranks, int ranks_on_device, double device_free_bytes,
                           solver::GpuPrecision precision, int device);

}  // namespace sph::distributed
