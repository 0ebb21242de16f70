#pragma once
// The double-precision CPU reference engine (OpenMP).
//
// Time integration, one step of size dt (kick-drift-kick leapfrog with the velocity
// gradient evaluated at mid-step):
//   1. v^{n+1/2} = v^n + dt/2 a^n                     (soil; bodies: rigid_body.hpp kick)
//   2. x^{n+1/2} = x^n + dt/2 v^{n+1/2}               (soil; bodies: drift dt/2)
//   3. pass A at (x^{n+1/2}, v^{n+1/2}): velocity gradient L (Eqs. 23-24) and drho/dt (15);
//      rho^{n+1} = rho^n + dt drho/dt; sigma^{n+1} = DP update of sigma^n over dt with L
//      (drucker_prager.hpp); then R (artificial stress) and c_s from the new state
//   4. x^{n+1} = x^{n+1/2} + dt/2 v^{n+1/2}
//   5. pass B at (x^{n+1}, v^{n+1/2}, rho^{n+1}, sigma^{n+1}): a^{n+1} (Eq. 16), body force
//      and torque (Eqs. 27-28, 30-31)
//   6. v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}
// dt = C h / (c_s + |v|max), also <= f sqrt(h / |a|max) (SPEC 1), from the state at step start.
// The rules around the passes (dt, the bodies' kicks and drifts, impulses, energy accounting,
// the common checkpoint part) are EngineCore's (sph/run/engine_core.hpp), shared with the GPU
// engine; the pair rules are the run's Formulation's (sph/physics/formulation.hpp).
//
// Watchdog (sph/run/watchdog.hpp): pass A checks every particle's new stress and density, the
// closing kick every soil particle's velocity (and the runaway bound) and position, step() the
// bodies; a failure throws SimulationUnstable at the end of the step.
//
// Determinism: every floating-point sum over particles goes through fixed blocks added in block
// order (src/block_sums.hpp), max reductions are exact, the neighbour lists are sorted, so the
// state after a step depends on the state before it only, not on the thread count or schedule.
// That is what makes a run restored from save_state() bit-identical to the uninterrupted one.
//
// Subdomains (cpu_domain.hpp): with CpuEngineOptions::domain set, the engine is one subdomain of
// a decomposed bed: its arrays hold the owned particles first and read-only ghosts after them;
// every loop that integrates or sums runs over the owned ones, the sums and maxima go through
// the domain, the domain migrates particles and rebuilds the ghosts at each neighbour-list build
// and refreshes the ghosts before each pass. Without a domain (the default) owned == all
// particles and the engine does exactly what it did before the hooks existed.
//
// Symmetry planes (scene domain.symmetry): the engine makes its own domain, a MirrorDomain
// (mirror_domain.hpp), whose ghosts are the mirror images of the particles near the planes.
#include <memory>
#include <string>
#include <vector>

#include "sph/physics/constitutive/drucker_prager_model.hpp"
#include "sph/physics/material.hpp"
#include "sph/physics/pair_terms.hpp"
#include "sph/physics/rigid_body.hpp"
#include "sph/bodies/host_rigid_body.hpp"
#include "sph/reference/cpu_domain.hpp"
#include "sph/reference/neighbour_list.hpp"
#include "sph/reference/pair_schedule.hpp"
#include "sph/run/engine.hpp"
#include "sph/run/engine_core.hpp"
#include "sph/scene/scene.hpp"

namespace sph::reference {

class MirrorDomain;

/// How the neighbour passes visit pairs: `symmetric` computes each pair's term once and adds it
/// to both particles (pair_schedule.hpp, same bits for any thread count); `gather` has each
/// particle sum over its own neighbours (every pair twice, as the GPU engine does). The two agree
/// to round-off (CpuPairLoop tests); symmetric is about twice as fast.
enum class PairLoop { symmetric, gather };

struct CpuEngineOptions {
  int threads = 0;                    ///< 0: OpenMP default
  double skin_ratio = 0.3;            ///< Verlet skin in dp
  bool track_wall_reaction = false;   ///< also evaluate forces on wall particles (momentum tests)
  bool sort_particles = true;         ///< reorder particles by cell at each list rebuild
  bool specialise_terms = true;       ///< passes for the scene's terms only (GpuEngineOptions::specialise_terms)
  PairLoop pair_loop = PairLoop::symmetric;
  /// Run as one subdomain of a decomposed bed (not owned; must outlive the engine). nullptr: alone.
  CpuDomain* domain = nullptr;
};

/// What pass A reads of a neighbour, packed in one cache line.
struct KinematicRecord {
  Vec3<double> position, velocity;
  double mass, density;
};

/// What pass B reads of a neighbour, packed contiguously.
struct MomentumRecord {
  MomentumPoint<double> point;
  double mass;
  std::int32_t body_id;
  std::uint8_t kind;
  bool tensile;  ///< R != 0 (some principal stress in tension)
};

/// Pass A's sums of one particle (Eqs. 15, 23-24).
struct VelocityGradientSum {
  Mat3<double> velocity_gradient;
  double density_rate = 0;
  VelocityGradientSum& operator+=(const VelocityGradientSum& o) {
    velocity_gradient += o.velocity_gradient;
    density_rate += o.density_rate;
    return *this;
  }
};

/// Pass B's sums of one particle: dv/dt and its viscous, artificial-stress and repulsion parts.
struct MomentumSum {
  Vec3<double> acceleration{}, viscous{}, artificial_stress{}, repulsion{};
  MomentumSum& operator+=(const MomentumSum& o) {
    acceleration += o.acceleration;
    viscous += o.viscous;
    artificial_stress += o.artificial_stress;
    repulsion += o.repulsion;
    return *this;
  }
};

class CpuEngine final : public Engine {
 public:
  CpuEngine(const Scene& scene, ParticleSet particles, CpuEngineOptions options = {});
  ~CpuEngine() override;

  using Engine::step;
  void step(double time_limit) override;
  StepDiagnostics diagnostics() override;
  std::vector<BodyDiagnostics> body_diagnostics() override;
  void copy_particles(ParticleSet& out) override;
  void release_bodies() override;
  void hold_bodies() override;
  void set_settling(bool on) override { core_.set_settling(on); }
  /// The engine part (EngineState::data): every ParticleSet array in the current (sorted) order,
  /// a^n, the positions at the last neighbour-list build (which, with the order, determine the
  /// list: restore_state rebuilds it from them without re-sorting, giving the same list) and the
  /// neighbour-list build count; the options that shape the list are checked on restore. The
  /// common part (EngineCore::save) carries the bodies, clock, impulses and energy accounting.
  /// Not saved, because every step recomputes them before reading them: the artificial stress R
  /// and the new densities (pass A writes them for every particle before pass B reads them) and
  /// the pass scratch records.
  ///
  /// With a domain (a decomposed run) each subdomain's part (its arrays, owned and ghosts, and
  /// owned_count) goes to CpuDomain::gather_state, which assembles one record for all of them;
  /// restore_state takes this subdomain's part back (CpuDomain::scatter_state) and continues
  /// exactly, with the same number of subdomains.
  void save_state(EngineState& out) override;
  void restore_state(const EngineState& state) override;

  double time() const override { return core_.time(); }
  std::int64_t step_count() const override { return core_.step(); }
  /// All particles of the run: with a domain, those of every subdomain (ghosts not counted).
  std::size_t particle_count() const override { return options_.domain ? global_count_ : p_.size(); }
  std::string name() const override { return "cpu-reference"; }
  std::string precision() const override { return "float64"; }
  std::string device_description() const override;

  /// Estimated host bytes per particle (state, scratch and neighbour list) at h/dp.
  static double bytes_per_particle(double smoothing_length_ratio, double skin_ratio = 0.3);

  const ParticleSet& particles() const { return p_; }   ///< owned particles, then ghosts
  /// The symmetry planes' domain (a scene with domain.symmetry), else nullptr.
  const MirrorDomain* mirror_domain() const { return mirror_.get(); }
  const std::vector<HostRigidBody>& bodies() const { return core_.bodies(); }
  std::size_t neighbour_list_builds() const { return list_builds_; }

  // ---- Subdomain access, for a CpuDomain (cpu_domain.hpp) ----
  /// Particles this engine integrates: the first owned_count() of particles(); the rest are ghosts.
  std::size_t owned_count() const { return owned_; }
  /// Radius of the neighbour search, 2h + skin: the halo width a domain must provide.
  double search_radius() const { return 2.0 * h_ + options_.skin_ratio * dp_; }
  /// Resizes every per-particle array to n, of which the first `owned` are owned (new entries
  /// are zero until the caller fills them).
  void resize_particles(std::size_t n, std::size_t owned);
  /// f(name, std::vector<T>&) for every per-particle array that carries state from one pass or
  /// step to the next: the ParticleSet fields, a^n and the artificial stress R.
  /// A particle moved with all of them is the same particle on its new owner.
  template <class F>
  void for_each_particle_field(F&& f) {
    for_each_set_field(p_, f);
    f("ax", ax_); f("ay", ay_); f("az", az_);
    f("rxx", rxx_); f("ryy", ryy_); f("rzz", rzz_); f("rxy", rxy_); f("ryz", ryz_); f("rxz", rxz_);
  }
  /// The fields a ghost needs before `stage`: what that pass reads of a neighbour (its
  /// KinematicRecord or MomentumRecord) that changes within a step.
  template <class F>
  void for_each_halo_field(HaloStage stage, F&& f) {
    f("x", p_.x); f("y", p_.y); f("z", p_.z); f("vx", p_.vx); f("vy", p_.vy); f("vz", p_.vz);
    f("density", p_.density);
    if (stage == HaloStage::momentum) {
      f("sxx", p_.sxx); f("syy", p_.syy); f("szz", p_.szz); f("sxy", p_.sxy); f("syz", p_.syz); f("sxz", p_.sxz);
      f("rxx", rxx_); f("ryy", ryy_); f("rzz", rzz_); f("rxy", rxy_); f("ryz", ryz_); f("rxz", rxz_);
    }
  }
  /// Every array of a ParticleSet with its checkpoint name.
  template <class Set, class F>
  static void for_each_set_field(Set& p, F&& f) {
    f("x", p.x); f("y", p.y); f("z", p.z); f("vx", p.vx); f("vy", p.vy); f("vz", p.vz);
    f("mass", p.mass); f("density", p.density);
    f("sxx", p.sxx); f("syy", p.syy); f("szz", p.szz); f("sxy", p.sxy); f("syz", p.syz); f("sxz", p.sxz);
    f("plastic_strain", p.plastic_strain); f("kind", p.kind); f("body_id", p.body_id); f("id", p.id);
    f("body_rx", p.body_rx); f("body_ry", p.body_ry); f("body_rz", p.body_rz);
  }

 private:
  /// |v|^2 max over moving particles, |a|^2 max over soil, over the whole run (EngineCore::begin_step).
  void particle_maxima(double& speed_max2, double& accel_max2);
  void drift(double dt);
  void update_body_particles();
  void ensure_neighbours();
  void rebuild_neighbours();
  void build_list_from_built_positions();
  void pass_velocity_gradient(double dt);
  void pass_momentum();
  /// The boundary particles' stress from their soil neighbours, between passes A and B, for a
  /// treatment that extrapolates it (physics/boundary/adami.hpp); then their ghosts again.
  void pass_boundary_stress();
  bool extrapolates_boundary_stress() const { return extrapolates_boundary_stress_; }
  /// The treatment's traits, fixed for the run (boundary_rules.hpp): whether boundary particles'
  /// elastic energy counts, whether their stress comes from the extrapolation pass.
  bool boundary_elastic_energy_ = true, extrapolates_boundary_stress_ = false;
  void reduce_body_forces();
  void kick(double half_dt, bool closing);
  void save_particle_state(StateRecord& r) const;
  void global_sum(double* values, std::size_t k) {
    if (options_.domain) options_.domain->sum(values, k);
  }
  void global_max(double* values, std::size_t k) {
    if (options_.domain) options_.domain->max(values, k);
  }
  void refresh_ghosts(HaloStage stage) {
    if (options_.domain) options_.domain->refresh(*this, stage);
  }
  /// report_instability over the owned particles of every subdomain.
  [[noreturn]] void fail_unstable();

  Scene scene_;
  CpuEngineOptions options_;
  std::unique_ptr<MirrorDomain> mirror_;  // options_.domain with symmetry planes
  bool decomposed_ = false;               // a subdomain of an MPI run (options.domain given)
  ParticleSet p_;
  EngineCore core_;
  DruckerPragerModel::Parameters<double> material_;
  std::vector<double> ax_, ay_, az_;                  // a^n
  std::vector<double> rxx_, ryy_, rzz_, rxy_, ryz_, rxz_;  // artificial stress R
  std::vector<double> density_next_;
  std::vector<double> x_built_, y_built_, z_built_;   // positions at the last list build
  std::vector<KinematicRecord> kinematic_records_;  // pass A scratch
  std::vector<MomentumRecord> momentum_records_;    // pass B scratch
  std::vector<VelocityGradientSum> velocity_gradient_sums_;  // pass A sums (symmetric pair loop)
  std::vector<MomentumSum> momentum_sums_;                   // pass B sums (symmetric pair loop)
  NeighbourList neighbours_;
  PairSchedule pair_schedule_;  // the list's pairs, once each (symmetric pair loop)
  bool brute_force_ = false;
  bool symmetric_pairs() const { return options_.pair_loop == PairLoop::symmetric; }
  std::size_t list_builds_ = 0;
  double h_ = 0, dp_ = 0;
  std::size_t owned_ = 0;        // particles integrated here (all of them without a domain)
  std::size_t global_count_ = 0; // with a domain: particles of all subdomains
  PairTermPowers viscous_powers_, artificial_stress_powers_;  // of the last pass B
  double unstable_ = 0;        // particles the watchdog flagged this step
  std::vector<double> block_partials_;  // scratch of ordered_block_sums
};

}  // namespace sph::reference
