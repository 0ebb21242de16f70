// sph-mpi --engine gpu checks GPU memory (issue 15, item 7): the ranks sharing a device hold
// their slabs on it together; a scene that cannot fit is a SceneError naming the keys.
#include <gtest/gtest.h>

#include <string>

#include "sph/distributed/gpu_rank_memory.hpp"
#include "sph/scene/scene_loader.hpp"
#include "sph/scene/scene_memory.hpp"

namespace {

sph::Scene paper_scene() {
  return sph::load_scene(std::string(SPH_SOURCE_DIR) + "/data/scenes/paper/footpad-case2-v4-m1.5.yaml");
}

TEST(GpuRankMemory, ASceneThatDoesNotFitTheSharedDeviceIsRefusedNamingTheKeys) {
  const sph::Scene scene = paper_scene();  // ~29 million particles
  // Two ranks of two on one 4 GiB device: ~29e6 x 160 B x 1.5 / 2 x 2 ~ 7 GB > 3.6 GB.
  try {
    sph::distributed::check_gpu_rank_memory(scene, 2, 2, 4.0 * 1073741824.0, sph::solver::GpuPrecision::float32, 0);
    FAIL() << "no SceneError";
  } catch (const sph::SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("numerics.particle_spacing_m"), std::string::npos) << what;
    EXPECT_NE(what.find("GPU memory of device 0"), std::string::npos) << what;
  }
}

TEST(GpuRankMemory, TheSameSceneFitsWhenTheRanksSpreadOverDevicesOrTheDeviceIsLarge) {
  const sph::Scene scene = paper_scene();
  // One of four ranks per 16 GiB device: ~29e6 x 160 B x 1.5 / 4 ~ 1.7 GB.
  EXPECT_NO_THROW(sph::distributed::check_gpu_rank_memory(scene, 4, 1, 16.0 * 1073741824.0,
                                                          sph::solver::GpuPrecision::float32, 1));
  // Unknown free memory (no device answer): no check.
  EXPECT_NO_THROW(sph::distributed::check_gpu_rank_memory(scene, 2, 2, 0.0, sph::solver::GpuPrecision::float64, 0));
}

}  // namespace
