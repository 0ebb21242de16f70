#pragma once
// The rules both engines share around their neighbour passes (issue 15, item 2), held once:
// the time-step limits (SPEC 1), the bodies' kicks and drifts with the impulses of walls and
// gravity, the energy accounting (pair-term work through the kicks, plastic work, damping), the
// common part of a checkpoint and the step's common diagnostics. Each engine owns one EngineCore
// and supplies what only it can measure: its particles' maxima, the bodies' loads and the
// sums of its passes (over every subdomain of a decomposed run). The core never touches particles.
//
// One name, one meaning: `runaway_speed` is the watchdog's bound (run.runaway_speed_m_s), never
// a measured speed; `sound_speed` is the model's P-wave speed at the bed's density, the c_s of
// the CFL limit and, by default, of the artificial viscosity (issue 15, item 7), whose c_s is
// `viscosity_sound_speed` (numerics.viscosity_sound_speed, issue 17 item 2).
#include <cstdint>
#include <functional>
#include <vector>

#include "sph/bodies/host_rigid_body.hpp"
#include "sph/physics/boundary/boundary_rules.hpp"
#include "sph/run/engine.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/run/pair_term_work.hpp"
#include "sph/run/watchdog.hpp"
#include "sph/scene/scene.hpp"

namespace sph {

class EngineCore {
 public:
  /// Bodies from the scene at rest in their motion (release_bodies() gives them their velocity).
  explicit EngineCore(const Scene& scene);

  // ---- Time step (SPEC 1) ----
  /// c_s = sqrt((K + 4G/3) / rho0).
  double sound_speed() const { return sound_speed_; }
  /// The c_s of the artificial viscosity: sound_speed(), or sqrt(E / rho0) with
  /// numerics.viscosity_sound_speed: bar.
  double viscosity_sound_speed() const { return viscosity_sound_speed_; }
  double runaway_speed() const { return runaway_speed_; }
  /// rho0, c_p^2 and g for the boundary treatment (physics/boundary/boundary_rules.hpp).
  const BoundaryParameters<double>& boundary_parameters() const { return boundary_parameters_; }
  /// Body b's linear acceleration F/M + g under its motion, from the last force pass (the
  /// wall acceleration a_w of boundary/adami.hpp).
  Vec3<double> body_acceleration(std::size_t b) const;
  /// The coming step's dt: min(C h / (c_s + |v|max), f sqrt(h / |a|max)), where |a|max also
  /// covers each body's linear acceleration |F/M + g|, cut so that the step ends at time_limit
  /// when it would pass it. `speed_max2` and `accel_max2` are the engine's particle maxima
  /// (squared) over the whole run.
  double begin_step(double speed_max2, double accel_max2, double time_limit);
  /// The step is done: step count + 1, time + dt (time_limit exactly for a cut step).
  void end_step();
  double time() const { return time_; }
  double dt() const { return dt_; }
  std::int64_t step() const { return step_; }

  // ---- Settling ----
  void set_settling(bool on) { settling_ = on; }
  bool settling() const { return settling_; }
  /// The factor a kick of half length h multiplies soil velocities by: exp(-rate h) while
  /// settling, else 1.
  double kick_damping(double half_dt) const;

  // ---- Bodies ----
  std::vector<HostRigidBody>& bodies() { return bodies_; }
  const std::vector<HostRigidBody>& bodies() const { return bodies_; }
  void release_bodies();
  void hold_bodies();
  /// Half kick of every body by its last loads (host_rigid_body.hpp), and the impulses of the
  /// walls and of gravity on the moving masses over half_dt (the kicks' weights).
  void kick_bodies(double half_dt);
  void drift_bodies(double dt);
  /// The loads of the last force pass: body b's force and torque about its centre of mass in
  /// body_sums[6b .. 6b+5] (sums of m a over its particles), and the sum of m a over the wall
  /// particles (the walls' action on the rest is minus that).
  void set_loads(const double* body_sums, const Vec3<double>& wall_particle_sum);
  /// The same pass's split of each body's axial force (AxialForceParts): body b's viscosity,
  /// artificial-stress and repulsion parts in parts[3b .. 3b+2] (sums of m a_z over its particles).
  void set_axial_force_parts(const double* parts);
  Vec3<double> wall_force() const { return wall_force_; }
  /// Every body's state and loads (Engine::body_diagnostics), the whole body's in a symmetric
  /// domain (domain.symmetry: the computed share's loads as the whole body's, symmetry.hpp).
  std::vector<BodyDiagnostics> body_diagnostics() const;
  bool bodies_are_sane() const;
  /// A body's diagnostics with its loads as the whole body's (unchanged without symmetry).
  BodyDiagnostics whole_body(BodyDiagnostics d) const;
  /// The watchdog's report (watchdog.hpp) at the current step: names the first bad body, else the
  /// lowest-id bad particle of `owned` (this engine's particles). A subdomain passes its domain's
  /// agreement (`agree`: every subdomain's scan to the one report they all throw); alone, nullptr.
  [[noreturn]] void report_unstable(const ParticleSet& owned, const Scene& scene,
                                    const std::function<InstabilityReport(const InstabilityReport&)>& agree) const;

  // ---- Energy ----
  /// Soil mass over the whole run (the gravity impulse needs it).
  void set_soil_mass(double kg) { soil_mass_ = kg; }
  double soil_mass() const { return soil_mass_; }
  void add_plastic_work(double j) { accumulated_.plastic_dissipated += j; }
  void add_damping_removed(double j) { accumulated_.damping_removed += j; }
  /// The opening kick of half length h: the work of the last pass B's pair terms in it.
  void open_kick(double half_dt);
  /// After pass B: its pair terms' powers, and their work in the closing kick of half length h
  /// with damping d (pair_term_work.hpp). At construction (the first pass B) h = 0.
  void close_kick(const PairTermPowers& viscous, const PairTermPowers& artificial_stress, double half_dt,
                  double damping);
  const EnergyBudget& accumulated() const { return accumulated_; }

  // ---- Checkpoint and diagnostics ----
  /// The common part of `engine`'s state; the engine adds its own part to `data`.
  EngineState save(const Engine& engine) const;
  /// Takes back the common part (require_compatible first).
  void restore(const EngineState& state);
  /// Throws unless a state saved by a decomposed run is restored into a subdomain engine and
  /// one of a single process into a lone engine, naming the command that continues it.
  static void require_same_decomposition(const EngineState& state, bool decomposed);
  /// Step, time, dt, the accumulated energy terms, the bodies (their energy, momentum and
  /// speed) and the impulses; `max_speed2` is the particles' and grows to cover the bodies'.
  /// In a symmetric domain every sum is the whole domain's (energies times 1, 2 or 4, vectors
  /// by symmetry.hpp's rules): `d` comes with the engine's sums over its computed part.
  void add_diagnostics(StepDiagnostics& d, double max_speed2) const;

 private:
  double gravity_ = 0, h_ = 0, cfl_ = 0, force_factor_ = 0, settling_damping_per_s_ = 0;
  double sound_speed_ = 0, viscosity_sound_speed_ = 0, runaway_speed_ = 0;
  BoundaryParameters<double> boundary_parameters_;
  double time_ = 0, dt_ = 0, time_limit_ = 0;
  bool last_ = false, settling_ = false;
  std::int64_t step_ = 0;
  std::vector<HostRigidBody> bodies_;
  Vec3<double> wall_force_, wall_impulse_, gravity_impulse_;
  double soil_mass_ = 0;
  MirrorPlanes<double> planes_;
  EnergyBudget accumulated_;  // the accumulated terms only
  PairTermWork viscous_work_, artificial_stress_work_;
};

}  // namespace sph
