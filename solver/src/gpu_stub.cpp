// Built instead of the CUDA sources when no CUDA compiler is available: the program still
// links, and --engine gpu says clearly why it cannot run.
#include <stdexcept>

#include "sph/solver/gpu_engine.hpp"

namespace sph::solver {

bool gpu_engine_built() { return false; }
bool gpu_usable(std::string* why, int) {
  if (why) *why = "this build has no GPU engine (no CUDA compiler was found at configure time)";
  return false;
}
std::string gpu_description(int) { return "none"; }
double gpu_free_memory_bytes(int) { return 0; }
std::unique_ptr<GpuEngine> make_gpu_engine(const Scene&, const ParticleSet&, const GpuEngineOptions&) {
  throw std::runtime_error("this build has no GPU engine: reconfigure on a machine with the CUDA toolkit");
}

}  // namespace sph::solver
