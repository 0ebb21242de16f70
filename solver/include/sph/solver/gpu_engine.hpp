#pragma once
// The CUDA engine (float32 by default, float64 for checks). This header is plain C++: the
// app and tests use it without CUDA. Availability is decided at run time: any CUDA error
// while probing (no driver, no device) counts as "no usable GPU".
#include <cstdint>
#include <memory>
#include <string>

#include "sph/particles/particle_set.hpp"
#include "sph/run/engine.hpp"
#include "sph/scene/scene.hpp"

namespace sph::solver {

class GpuDomain;  // gpu_domain.hpp

enum class GpuPrecision { float32, float64 };

/// The GPU engine's real type for a `--precision` value of `sph run` or `sph-mpi run`: float64
/// for "float64", float32 (the default) for "float32" or "" (not given).
inline GpuPrecision gpu_precision_from_option(const std::string& option) {
  return option == "float64" ? GpuPrecision::float64 : GpuPrecision::float32;
}

/// thread_per_particle: each thread gathers its particle's candidates (a warp then evaluates
/// the union of its 32 particles' neighbour sets); warp_per_particle: a warp tests 32
/// candidates of one particle at a time and evaluates the hits 32 at a time.
enum class NeighbourLoop { thread_per_particle, warp_per_particle };

struct GpuEngineOptions {
  GpuPrecision precision = GpuPrecision::float32;
  int device = 0;
  double skin_ratio = 0.2;            ///< cell-list skin in dp: re-sort when a particle moved > skin/2
  bool track_wall_reaction = false;   ///< also evaluate forces on wall particles (momentum tests)
  bool profile_phases = false;        ///< time each phase with CUDA events (benchmarks)
  /// How the neighbour loops of pass A (strain rate, density, stress update) and pass B (force,
  /// body reduction) spread over threads (solver/PERFORMANCE.md).
  NeighbourLoop strain_rate_loop = NeighbourLoop::thread_per_particle;
  NeighbourLoop force_loop = NeighbourLoop::thread_per_particle;
  /// Order the particles of each cell by octant at every sort, so that a warp's threads sit
  /// closer together (less divergence in the thread-per-particle loops).
  bool sort_by_octant = false;
  /// Cells per neighbour-search radius (2h + skin): 1 scans 27 cells of that size, 2 scans 125
  /// cells of half that size (about 58 % of the candidates), 3 scans 343 cells of a third (47 %;
  /// the fastest measured, solver/PERFORMANCE.md run 5).
  int cells_per_search_radius = 3;
  /// Kernels instantiated for the terms the scene uses (formulation.hpp FormulationTerms: no
  /// artificial stress with epsilon = 0); false: the general kernels (benchmarks, tests).
  bool specialise_terms = true;
  /// Run as one subdomain of a decomposed bed (gpu_domain.hpp; not owned, must outlive the
  /// engine); the engine is then built on this subdomain's particles and `whole_run` must point
  /// at every particle of the run (the body-frame table and the soil mass come from it; only
  /// read while constructing). nullptr: the engine runs alone.
  GpuDomain* domain = nullptr;
  const ParticleSet* whole_run = nullptr;
};

/// Device time of each phase of the steps taken since the last reset (milliseconds), from CUDA
/// events. Fused phases are reported together: the stress update runs inside pass A (the
/// strain-rate and density pass) and the body reduction inside pass B (the force pass).
struct GpuPhaseTimes {
  double sort_ms = 0;              ///< neighbour search: bounding box, cell keys, radix sort, reorder, cell table
  double integration_ms = 0;       ///< the three kick/drift kernels
  double strain_rate_and_stress_ms = 0;  ///< pass A: velocity gradient, density, Drucker-Prager update, R
  double force_and_body_ms = 0;    ///< pass B: momentum, body force and torque, step maxima
  std::int64_t steps = 0, sorts = 0;
};

/// The GPU engine's interface: an Engine plus its phase timings.
class GpuEngine : public Engine {
 public:
  virtual GpuPhaseTimes phase_times() const = 0;
  virtual void reset_phase_times() = 0;
};

/// What of `scene` the GPU engine cannot run, as a message naming the key and what is allowed;
/// "" if it can run all of it. The GPU engine has one neighbour search, its cell sort:
/// numerics.neighbour_search: brute_force is the CPU engine's oracle, which it used to ignore
/// without a word.
inline std::string gpu_unsupported(const Scene& scene) {
  if (scene.numerics.neighbour_search == NeighbourSearch::brute_force)
    return "numerics.neighbour_search: brute_force is the CPU reference engine's oracle search; the GPU engine has "
           "only its cell list; allowed with the GPU engine: cell_list (or run the CPU engine, --engine cpu)";
  return "";
}

/// True if this build has the CUDA engine.
bool gpu_engine_built();
/// True if a CUDA device can be used; otherwise `why` says what failed.
bool gpu_usable(std::string* why = nullptr, int device = 0);
/// "NVIDIA H100 80GB HBM3, compute capability 9.0, 79.1 GiB".
std::string gpu_description(int device = 0);
/// Free device memory in bytes (0 if unusable).
double gpu_free_memory_bytes(int device = 0);
/// Device bytes per particle of the engine at this precision (state, sort buffers, cells): one
/// definition for the engine and the stub of a build without CUDA, so that a memory check reads
/// the same everywhere.
inline double gpu_bytes_per_particle(GpuPrecision precision) {
  // Seven packed 4-vectors (28 reals) + a 4-vector sort scratch (4 reals) + tag + id + 4 sort
  // words (keys and values, double-buffered) + a 32-bit scratch, plus the cell table and CUB
  // temporary storage (about 1 word).
  const double real = precision == GpuPrecision::float32 ? 4.0 : 8.0;
  return 32.0 * real + 2 * 4.0 + 4 * 4.0 + 4.0 + 4.0;
}

/// Creates the engine; throws std::runtime_error naming what failed (out of memory: the
/// particle count and bytes per particle).
std::unique_ptr<GpuEngine> make_gpu_engine(const Scene& scene, const ParticleSet& particles,
                                           const GpuEngineOptions& options = {});

}  // namespace sph::solver
