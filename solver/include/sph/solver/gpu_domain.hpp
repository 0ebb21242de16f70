#pragma once
// The hooks through which a GPU engine runs as one subdomain of a decomposed bed
// (GpuEngineOptions::domain). distributed/ implements them with MPI (distributed/README.md);
// the engine knows nothing of MPI. Without a domain (nullptr, the default) none of this is
// called and the engine runs the code it ran before.
//
// With a domain the device arrays hold this subdomain's owned particles and its ghosts
// (read-only copies of particles other subdomains own, within the neighbour search radius of
// this slab), sorted by cell together, so a ghost is flagged in its tag, not placed at the end.
// At every sort the engine copies its owned particles to the host (GpuHostParticles), the
// domain migrates them and appends the ghosts (redistribute), and the engine uploads and sorts
// them; twice a step the ghosts' neighbour fields are refreshed (exchange_halo). Every call is
// collective: every subdomain makes it at the same point of the same step.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/run/engine_state.hpp"
#include "sph/run/watchdog.hpp"

namespace sph::solver {

/// A subdomain's particles on the host, in the device's number type and packing (the seven
/// packed 4-vectors of device_views.cuh, tag and id): what a particle carries from one step to
/// the next, so that a particle moved with all of it is the same particle on its new owner.
/// The first `owned` entries are owned; after redistribute() the ghosts follow them.
template <class Real>
struct GpuHostParticles {
  using Packed = std::array<Real, 4>;
  std::size_t owned = 0;
  double search_radius_m = 0;  ///< the halo width the ghosts must cover (2h + the engine's margin)
  std::vector<Packed> position_mass, velocity_density, stress_a, stress_b, stress_c, acceleration_strain,
      position_low_density_next;
  std::vector<std::uint32_t> tag;
  std::vector<std::int32_t> id;

  std::size_t size() const { return id.size(); }
  std::size_t owned_count() const { return owned; }
  double search_radius() const { return search_radius_m; }
  /// Coordinate `axis` (0 x, 1 y, 2 z) of particle i: high plus low word, as the engine holds it.
  double coordinate(std::size_t i, int axis) const {
    return static_cast<double>(position_mass[i][static_cast<std::size_t>(axis)]) +
           static_cast<double>(position_low_density_next[i][static_cast<std::size_t>(axis)]);
  }
  void resize_particles(std::size_t n, std::size_t owned_count) {
    for_each_particle_field([n](const char*, auto& v) { v.resize(n); });
    owned = owned_count;
  }
  /// f(name, std::vector<T>&) for every per-particle array.
  template <class F>
  void for_each_particle_field(F&& f) {
    f("position_mass", position_mass); f("velocity_density", velocity_density);
    f("stress_a", stress_a); f("stress_b", stress_b); f("stress_c", stress_c);
    f("acceleration_strain", acceleration_strain); f("position_low_density_next", position_low_density_next);
    f("tag", tag); f("id", id);
  }
};

class GpuDomain {
 public:
  virtual ~GpuDomain() = default;
  /// values[0 .. k) summed over the subdomains; every subdomain gets the same bits.
  virtual void sum(double* values, std::size_t k) = 0;
  /// values[0 .. k) replaced by their maxima over the subdomains.
  virtual void max(double* values, std::size_t k) = 0;
  /// At each sort, with `particles` holding the owned particles only: moves those that left this
  /// subdomain to their owners and takes those that entered it (the boundaries may move first),
  /// then appends the ghosts (full copies, grouped by source subdomain) and remembers which owned
  /// particle (its index here) each other subdomain gets (halo_send_indices()).
  virtual void redistribute(GpuHostParticles<float>& particles) = 0;
  virtual void redistribute(GpuHostParticles<double>& particles) = 0;
  /// The owned particles (indices into the last redistribute's arrays) other subdomains get as
  /// ghosts, grouped by destination in subdomain order: the order of exchange_halo's records.
  virtual std::vector<std::uint32_t> halo_send_indices() const = 0;
  /// Ghosts of the last redistribute (the records exchange_halo writes).
  virtual std::size_t ghost_count() const = 0;
  /// Sends halo_send_indices().size() records of `record_bytes` each (in that order) and receives
  /// ghost_count() records into `received`, in the order of the ghosts after the owned particles.
  virtual void exchange_halo(const unsigned char* sent, std::size_t record_bytes, unsigned char* received) = 0;
  /// As reference::CpuDomain::agree_on_instability: the report every subdomain agrees on.
  virtual InstabilityReport agree_on_instability(const InstabilityReport& local) = 0;
  /// Particles owned by all subdomains together.
  virtual std::size_t global_particle_count(std::size_t owned) = 0;
  /// Checkpoints: as reference::CpuDomain::gather_state / scatter_state.
  virtual void gather_state(const StateRecord& local, StateRecord& gathered) = 0;
  virtual StateRecord scatter_state(const StateRecord& gathered) = 0;
};

}  // namespace sph::solver
