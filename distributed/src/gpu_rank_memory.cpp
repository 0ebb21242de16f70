#include "sph/distributed/gpu_rank_memory.hpp"

#include <algorithm>
#include <string>

#include "sph/scene/scene_loader.hpp"

namespace sph::distributed {

void check_gpu_rank_memory(const Scene& scene, int ranks, int ranks_on_device, double device_free_bytes,
                           solver::GpuPrecision precision, int device) {
  if (device_free_bytes <= 0) return;
  const double slab_share = 1.5 / std::max(ranks, 1);  // the same share check_host_memory allows a rank
  const double per_particle = solver::gpu_bytes_per_particle(precision) * slab_share * std::max(ranks_on_device, 1);
  check_memory(scene, per_particle, 0.9 * device_free_bytes,
               "gpu ranks (GPU memory of device " + std::to_string(device) + ", its " +
                   std::to_string(ranks_on_device) + " rank(s) together)");
}

}  // namespace sph::distributed
