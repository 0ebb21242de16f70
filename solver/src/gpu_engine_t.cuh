#pragma once
// The CUDA engine's class, shared by its translation units: gpu_engine.cu (construction, the
// step, the neighbour search, diagnostics), gpu_engine_state.cu (checkpoints, the watchdog's
// report) and gpu_engine_domain.cu (a subdomain of a decomposed run, gpu_domain.hpp). Private to
// solver/src: users see gpu_engine.hpp.
#include <cub/device/device_radix_sort.cuh>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <type_traits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cuda_check.cuh"
#include "device_buffer.cuh"
#include "device_views.cuh"
#include "gpu_kernels.cuh"
#include "mirror_kernels.cuh"
#include "sph/bodies/host_rigid_body.hpp"
#include "sph/run/engine_core.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/run/halo_stage.hpp"
#include "sph/run/watchdog.hpp"
#include "sph/solver/gpu_domain.hpp"
#include "sph/solver/gpu_engine.hpp"

namespace sph::solver::detail {

constexpr int kBlock = 128;

inline unsigned blocks_for(std::size_t n, int block = kBlock) {
  return static_cast<unsigned>((n + static_cast<std::size_t>(block) - 1) / static_cast<std::size_t>(block));
}

inline float bits_to_float(unsigned int b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

/// Start/stop CUDA events of one phase; accumulates elapsed device time at each step's end.
class PhaseTimer {
 public:
  PhaseTimer() = default;
  ~PhaseTimer() {
    for (cudaEvent_t e : events_) cudaEventDestroy(e);
  }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;
  void enable() {
    enabled_ = true;
  }
  void start() { record(); }
  void stop() { record(); }
  /// Adds the time between each start/stop pair recorded since the last collect (synchronises).
  double collect() {
    double total = 0;
    if (used_ == 0) return 0;
    SPH_CUDA_CHECK(cudaEventSynchronize(events_[used_ - 1]));
    for (std::size_t k = 0; k + 1 < used_; k += 2) {
      float ms = 0;
      SPH_CUDA_CHECK(cudaEventElapsedTime(&ms, events_[k], events_[k + 1]));
      total += ms;
    }
    used_ = 0;
    return total;
  }

 private:
  void record() {
    if (!enabled_) return;
    if (used_ == events_.size()) {
      cudaEvent_t e;
      SPH_CUDA_CHECK(cudaEventCreate(&e));
      events_.push_back(e);
    }
    SPH_CUDA_CHECK(cudaEventRecord(events_[used_++]));
  }
  bool enabled_ = false;
  std::vector<cudaEvent_t> events_;
  std::size_t used_ = 0;
};

template <class Real>
class GpuEngineT final : public GpuEngine {
 public:
  GpuEngineT(const Scene& scene, const ParticleSet& particles, const GpuEngineOptions& options);
  ~GpuEngineT() override = default;

  using Engine::step;
  void step(double time_limit) override;
  StepDiagnostics diagnostics() override;
  std::vector<BodyDiagnostics> body_diagnostics() override;
  void copy_particles(ParticleSet& out) override;
  void release_bodies() override;
  void hold_bodies() override;
  void set_settling(bool on) override { core_.set_settling(on); }
  void save_state(EngineState& out) override;
  void restore_state(const EngineState& state) override;
  double time() const override { return core_.time(); }
  std::int64_t step_count() const override { return core_.step(); }
  /// All particles of the run: with a domain, those of every subdomain (ghosts not counted).
  /// With symmetry planes, the particles computed (their mirror ghosts not counted).
  std::size_t particle_count() const override { return decomposed() ? global_count_ : owned_; }
  std::string name() const override { return "gpu"; }
  std::string precision() const override { return sizeof(Real) == 4 ? "float32" : "float64"; }
  std::string device_description() const override { return gpu_description(options_.device); }
  GpuPhaseTimes phase_times() const override { return phases_; }
  void reset_phase_times() override { phases_ = {}; }

 private:
  ParticleView<Real> view() const;
  CellView cell_view() const;
  /// The packed 4-vector buffers with their checkpoint names.
  std::vector<std::pair<const char*, DeviceBuffer<Real4<Real>>*>> fields4() {
    return {{"position_mass", &position_mass_},
            {"velocity_density", &velocity_density_},
            {"stress_a", &stress_a_},
            {"stress_b", &stress_b_},
            {"stress_c", &stress_c_},
            {"acceleration_strain", &acceleration_strain_},
            {"position_low_density_next", &position_low_density_next_}};
  }
  void sort_particles(double step_displacement = 0);
  void upload_poses();
  void set_body_particle_velocities();
  void pass_strain_rate(Real dt);
  void pass_momentum(Real half_dt_next_kick);
  /// The boundary stress of a treatment that extrapolates it (boundary/adami.hpp), then the
  /// ghosts again; nothing for the others.
  void pass_boundary_stress();
  int octant_bits() const { return options_.sort_by_octant ? 3 : 0; }
  /// f(Formulation) for the run's kernel (in Real), constitutive model and boundary treatment.
  template <class F>
  void with_device_formulation(F&& f) const;
  [[noreturn]] void report_unstable();

  // ---- A subdomain of a decomposed run (gpu_domain.hpp; gpu_engine_domain.cu). Without a
  // domain every one of these is a no-op and owned_ == n_. ----
  bool decomposed() const { return options_.domain != nullptr; }
  void global_sum(double* values, std::size_t k) {
    if (options_.domain) options_.domain->sum(values, k);
  }
  void global_max(double* values, std::size_t k) {
    if (options_.domain) options_.domain->max(values, k);
  }
  /// At a sort, before the cell keys: the owned particles to the host, the domain's migration
  /// and halo, the result back to the device (n_ and owned_ change).
  void redistribute();
  /// After the radix sort (`order`: pre-sort index of each sorted position; `spare`: a free
  /// buffer of n_ words): where the halo's sent particles and the ghosts now sit.
  void locate_halo(const std::uint32_t* order, std::uint32_t* spare);
  /// The owners' fields that the coming pass reads, copied into the ghosts.
  void refresh_ghosts(HaloStage stage);
  /// Per-particle device buffers for at least n particles (contents kept with keep_contents: the
  /// first n_ particles' fields, tags and ids; the sort's buffers never).
  void ensure_capacity(std::size_t n, bool keep_contents = false);

  // ---- Symmetry planes (scene domain.symmetry, mirror_kernels.cuh; gpu_engine_mirror.cu).
  // Without planes none of these is called. ----
  bool mirrored() const { return planes_.count() > 0; }
  /// At a sort, before the cell keys: drops the ghosts, folds back the soil that crossed a
  /// plane, appends a mirror ghost of every owned particle within the search radius of a plane
  /// (across x, across y, across both), each group in the current order (n_ changes).
  void rebuild_mirror_ghosts();
  /// After the radix sort: where each ghost and its source now sit.
  void locate_mirror_ghosts(const std::uint32_t* order, std::uint32_t* spare);
  /// Before a pass: the ghosts the images of their sources' fields that the pass reads.
  void refresh_mirror_ghosts(HaloStage stage);
  /// Writes, at out[base ..), the indices i < n_ (ascending) of the owned particles (ghosts =
  /// false) or of the owned particles within the search radius of every plane of `mask`; returns
  /// their count. `out` grows as needed, keeping out[0 .. base).
  std::size_t mirror_select(MirrorMask mask, bool ghosts, DeviceBuffer<std::uint32_t>& out, std::size_t base);
  /// The step maxima and sums of a pass B over every subdomain.
  void reduce_momentum_scalars();
  /// The particle arrays of save_state (owned ones only when decomposed) and their inverse.
  void save_particles(StateRecord& r);
  /// Every particle's tag and id on the host, and the device positions of the owned ones (all
  /// of them without a domain; a subdomain leaves out the ghosts of its last sort): what
  /// copy_particles, save_particles and redistribute take from the device.
  struct OwnedParticles {
    std::vector<std::uint32_t> tag;  ///< device order, ghosts included
    std::vector<std::int32_t> id;    ///< device order, ghosts included
    std::vector<std::size_t> at;     ///< device index of each owned particle, ascending
  };
  OwnedParticles download_owned() const;

  Scene scene_;
  GpuEngineOptions options_;
  std::size_t n_ = 0;
  EngineCore core_;  ///< dt, bodies, impulses, energy accounting, the common state
  DruckerPragerModel::Parameters<Real> material_;
  double h_, dp_;
  double search_radius_;  ///< 2h + the margin for motion since the last sort
  double cell_size_;      ///< search_radius_ / options_.cells_per_search_radius
  // Particle state as packed 4-vectors (device_views.cuh).
  DeviceBuffer<Real4<Real>> position_mass_, velocity_density_, stress_a_, stress_b_, stress_c_, acceleration_strain_,
      position_low_density_next_;
  DeviceBuffer<std::uint32_t> tag_;
  DeviceBuffer<std::int32_t> id_;
  // Sorting and cells.
  DeviceBuffer<std::uint32_t> keys_[2], order_[2], cell_begin_;
  DeviceBuffer<unsigned char> sort_temp_;
  DeviceBuffer<Real4<Real>> scratch4_;
  DeviceBuffer<std::uint32_t> scratch_u32_;
  DeviceBuffer<int> box_;
  int dims_[3] = {1, 1, 1};
  int sorted_key_buffer_ = 0;
  double displacement_bound_ = 1e300;  // forces a sort before the first pass
  // Bodies (their state: core_).
  std::vector<double> body_reach_;  ///< largest distance of a body particle from its centre of mass
  DeviceBuffer<BodyPose<Real>> poses_;
  DeviceBuffer<Real> body_offsets_;
  std::uint32_t first_body_id_ = 0;
  // Step reductions.
  DeviceBuffer<StepScalars> scalars_;
  DeviceBuffer<EnergySums> energy_sums_;
  StepScalars last_{};
  double soil_speed_max_ = 0, soil_accel_max_ = 0;  ///< measured by the last pass B (after the coming kick)
  PairTermPowers viscous_powers_, artificial_stress_powers_;  ///< of the last pass B
  PhaseTimer sort_timer_, integration_timer_, pass_a_timer_, pass_b_timer_;
  GpuPhaseTimes phases_;
  // Decomposed run: owned particles of this subdomain, of all subdomains; the halo.
  std::size_t owned_ = 0, global_count_ = 0;
  std::vector<std::uint32_t> halo_send_indices_;     ///< of the last redistribute (host order)
  DeviceBuffer<std::uint32_t> halo_send_at_, ghost_at_;  ///< sorted positions of sent particles, of ghosts
  DeviceBuffer<Real4<Real>> halo_records_;
  std::vector<Real4<Real>> halo_sent_host_, halo_received_host_;
  // Symmetry planes: ghost g mirrors the particle mirror_source_[g] (index before the sort)
  // across mirror_mask_[g]; after the sort it sits at mirror_ghost_at_[g], its source at
  // mirror_source_at_[g].
  MirrorPlanes<double> planes_;
  std::size_t mirror_ghosts_ = 0;
  DeviceBuffer<std::uint32_t> mirror_flags_, mirror_offsets_, mirror_source_, mirror_source_at_, mirror_ghost_at_;
  DeviceBuffer<MirrorMask> mirror_mask_;
  DeviceBuffer<unsigned char> mirror_scan_temp_;
};


}  // namespace sph::solver::detail
