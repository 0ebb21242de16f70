#pragma once
// reference::CpuDomain and solver::GpuDomain over MPI: the slab decomposition, the migration of
// particles between ranks, the halo (ghosts) and its refresh, the rank-ordered reductions
// (README.md). One rank runs one engine, CPU or GPU; the same migration and halo code serves
// both (the CPU engine's arrays, or a GPU engine's host copy at each of its sorts).
#include <mpi.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "sph/distributed/slab_decomposition.hpp"
#include "sph/particles/particle_set.hpp"
#include "sph/reference/cpu_domain.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/scene/scene.hpp"
#include "sph/solver/gpu_domain.hpp"
#include "sph/solver/gpu_engine.hpp"

namespace sph::distributed {

struct DecompositionOptions {
  /// Recut the slabs at a neighbour-list build when the imbalance (max/mean of the owned counts
  /// - 1) exceeds the one the last recut achieved by more than this. (Whole lattice planes go
  /// to one side of a cut, so a cut by count is not perfectly even: the tiny bed on 8 ranks
  /// starts 15 % out of balance, cut by count.)
  double rebalance_threshold = 0.05;
  /// Also recut every this many builds (0: only by the threshold).
  int rebalance_every_builds = 0;
};

/// What the decomposition did so far (this rank's view; the counts of particles are this rank's).
struct DecompositionStats {
  std::int64_t builds = 0;          ///< neighbour-list builds (migrations)
  std::int64_t rebalances = 0;      ///< of which with new cuts
  std::int64_t migrated_out = 0;    ///< particles this rank sent to another owner, over all builds
  std::int64_t ghosts = 0;          ///< ghosts at the last build
  std::int64_t max_ghosts = 0;
  std::int64_t halo_refreshes = 0;
};

class MpiDomain final : public reference::CpuDomain, public solver::GpuDomain {
 public:
  /// `slabs` must be the decomposition the engine's initial particles were taken by (initial()).
  MpiDomain(MPI_Comm comm, SlabDecomposition slabs, DecompositionOptions options = {});

  /// The initial decomposition of a whole particle set into `parts` slabs along `axis` (every
  /// rank computes it alike from the same set, no communication).
  static SlabDecomposition initial(const ParticleSet& all, int axis, int parts);
  /// The particles of `all` in slab `rank` (in their order in `all`).
  static ParticleSet take_slab(const ParticleSet& all, const SlabDecomposition& slabs, int rank);

  void sum(double* values, std::size_t k) override;
  void max(double* values, std::size_t k) override;
  void migrate(reference::CpuEngine& engine) override;
  void build_halo(reference::CpuEngine& engine) override;
  void refresh(reference::CpuEngine& engine, reference::HaloStage stage) override;
  void redistribute(solver::GpuHostParticles<float>& particles) override;
  void redistribute(solver::GpuHostParticles<double>& particles) override;
  std::vector<std::uint32_t> halo_send_indices() const override;
  std::size_t ghost_count() const override;
  void exchange_halo(const unsigned char* sent, std::size_t record_bytes, unsigned char* received) override;
  InstabilityReport agree_on_instability(const InstabilityReport& local) override;
  std::size_t global_particle_count(std::size_t owned) override;
  /// Entries "rankR.<name>" for every rank R on rank 0 (the engine's and the domain's: axis,
  /// cuts, halo lists, statistics), and "ranks".
  void gather_state(const StateRecord& local, StateRecord& gathered) override;
  StateRecord scatter_state(const StateRecord& gathered) override;

  const SlabDecomposition& slabs() const { return slabs_; }
  const DecompositionStats& stats() const { return stats_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return comm_; }
  /// Owned particles of every rank at the last build (rank order).
  const std::vector<std::int64_t>& owned_counts() const { return owned_counts_; }
  /// Imbalance of owned_counts(): max/mean - 1.
  double imbalance() const;

 private:
  /// migrate() and build_halo() of a CpuEngine or a GpuHostParticles (owned_count,
  /// search_radius, resize_particles, for_each_particle_field).
  template <class Subdomain>
  void migrate_particles(Subdomain& subdomain);
  template <class Subdomain>
  void build_halo_of(Subdomain& subdomain);

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  SlabDecomposition slabs_;
  DecompositionOptions options_;
  DecompositionStats stats_;
  std::vector<std::vector<std::uint32_t>> send_lists_;  ///< per rank: owned indices it gets as ghosts
  std::vector<std::size_t> recv_counts_, recv_first_;   ///< per rank: ghosts from it, first slot
  std::vector<std::int64_t> owned_counts_;
  double balanced_imbalance_ = 0;  ///< the imbalance just after the last recut
};

/// One rank's part of a decomposed CPU run: its domain and its engine (which uses the domain).
struct DistributedCpuEngine {
  std::unique_ptr<MpiDomain> domain;
  std::unique_ptr<reference::CpuEngine> engine;
};

/// One rank's part of a decomposed GPU run: its domain and its GPU engine.
struct DistributedGpuEngine {
  std::unique_ptr<MpiDomain> domain;
  std::unique_ptr<solver::GpuEngine> engine;
};

/// Decomposes `all` (every rank passes the same set, e.g. generate_particles(scene)) into one
/// slab per rank of `comm` along the bed's longest horizontal axis (or `slabs`, if given, for
/// tests), and builds this rank's engine on its slab (collective).
DistributedCpuEngine make_distributed_cpu_engine(const Scene& scene, const ParticleSet& all, MPI_Comm comm,
                                                 reference::CpuEngineOptions engine_options = {},
                                                 DecompositionOptions options = {},
                                                 const SlabDecomposition* slabs = nullptr);

/// The same for the GPU engine (engine_options.device: the rank's GPU; several ranks may share one).
DistributedGpuEngine make_distributed_gpu_engine(const Scene& scene, const ParticleSet& all, MPI_Comm comm,
                                                 solver::GpuEngineOptions engine_options = {},
                                                 DecompositionOptions options = {},
                                                 const SlabDecomposition* slabs = nullptr);

}  // namespace sph::distributed
