#pragma once
// The hooks through which a CpuEngine runs as one subdomain of a decomposed bed
// (CpuEngineOptions::domain). distributed/ implements them with MPI (distributed/README.md);
// the engine itself knows nothing of MPI. Without a domain (nullptr, the default) the engine
// runs alone and none of this is called.
//
// With a domain, the engine's particle arrays hold `owned` particles first, then ghosts: read-only
// copies of particles other subdomains own, within the neighbour search radius of this one.
// Kicks, drifts, passes A and B and every reduction run over the owned particles only; ghosts
// are read by the neighbour passes and never integrated. Every call below is collective: every
// subdomain makes it at the same point of the same step.
#include <cstddef>

#include "sph/run/engine_state.hpp"
#include "sph/run/halo_stage.hpp"
#include "sph/run/watchdog.hpp"

namespace sph::reference {

class CpuEngine;

/// CpuEngine::for_each_halo_field lists the fields of each stage.
using sph::HaloStage;

class CpuDomain {
 public:
  virtual ~CpuDomain() = default;
  /// values[0 .. k) summed over the subdomains; every subdomain gets the same bits.
  virtual void sum(double* values, std::size_t k) = 0;
  /// values[0 .. k) replaced by their maxima over the subdomains.
  virtual void max(double* values, std::size_t k) = 0;
  /// At each neighbour-list build, with the ghosts already dropped: moves owned particles that
  /// left this subdomain to their new owners and takes those that entered it (it may move the
  /// subdomain boundaries first), through CpuEngine::resize_particles / for_each_particle_field.
  virtual void migrate(CpuEngine& engine) = 0;
  /// Then, after the engine sorted its owned particles: appends the ghosts (full copies) and
  /// remembers which owned particle each other subdomain gets, for refresh().
  virtual void build_halo(CpuEngine& engine) = 0;
  /// Copies the owners' current fields of `stage` into the ghosts (the same ghosts as at the
  /// last build_halo()).
  virtual void refresh(CpuEngine& engine, HaloStage stage) = 0;
  /// The watchdog found a bad state somewhere (the flag is a global sum, so every subdomain
  /// calls this at the same step): `local` is this subdomain's scan of its owned particles;
  /// returns the report all subdomains agree on (the worst problem, the lowest particle id,
  /// bad particles counted over all).
  virtual InstabilityReport agree_on_instability(const InstabilityReport& local) = 0;
  /// Particles owned by all subdomains together.
  virtual std::size_t global_particle_count(std::size_t owned) = 0;
  /// Checkpoints (CpuEngine::save_state): `local` is this subdomain's engine state; the domain
  /// adds its own and assembles every subdomain's into `gathered` on the subdomain that writes
  /// the checkpoint (the others' `gathered` may stay empty), with an integer "ranks".
  virtual void gather_state(const StateRecord& local, StateRecord& gathered) = 0;
  /// The reverse (CpuEngine::restore_state): this subdomain's engine state from a gathered
  /// record (which every subdomain has), the domain's own state restored from it. Throws
  /// std::runtime_error if the record is of another number of subdomains.
  virtual StateRecord scatter_state(const StateRecord& gathered) = 0;
};

}  // namespace sph::reference
