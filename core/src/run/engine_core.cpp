#include "sph/run/engine_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sph/physics/constitutive/drucker_prager_model.hpp"
#include "sph/run/watchdog.hpp"

namespace sph {

EngineCore::EngineCore(const Scene& scene)
    : gravity_(scene.numerics.gravity_m_s2),
      h_(scene.smoothing_length_m()),
      cfl_(scene.numerics.cfl_number),
      force_factor_(scene.numerics.force_time_step_factor),
      settling_damping_per_s_(scene.initial_state.settling_damping_per_s),
      sound_speed_(DruckerPragerModel::wave_speed(derived_material(scene), scene.material.density_kg_m3)),
      viscosity_sound_speed_(scene.numerics.viscosity_sound_speed == ViscositySoundSpeed::bar
                                 ? std::sqrt(scene.material.youngs_modulus_pa / scene.material.density_kg_m3)
                                 : sound_speed_),
      runaway_speed_(resolved_runaway_speed(scene)),
      boundary_parameters_(sph::boundary_parameters(scene)),
      planes_(sph::mirror_planes(scene)) {
  const double z_surface = bed_surface_z(scene);
  for (const BodyParams& b : scene.bodies)
    bodies_.push_back(make_host_rigid_body(b, z_surface, 1.0 / planes_.domain_factor()));
}

Vec3<double> EngineCore::body_acceleration(std::size_t b) const {
  return linear_acceleration(bodies_[b].state, bodies_[b].force, Vec3<double>{0.0, 0.0, -gravity_});
}

double EngineCore::begin_step(double speed_max2, double accel_max2, double time_limit) {
  // dt = C h / (c_s + |v|max), dt <= f sqrt(h / |a|max)   (SPEC 1)
  for (const HostRigidBody& b : bodies_) {
    const Vec3<double> a = (1.0 / b.state.mass) * b.force + Vec3<double>{0.0, 0.0, -gravity_};
    accel_max2 = std::max(accel_max2, norm2(a));
  }
  double dt = cfl_ * h_ / (sound_speed_ + std::sqrt(speed_max2));
  if (accel_max2 > 0) dt = std::min(dt, force_factor_ * std::sqrt(h_ / std::sqrt(accel_max2)));
  last_ = time_ + dt >= time_limit;
  time_limit_ = time_limit;
  dt_ = step_within(time_, dt, time_limit);
  return dt_;
}

void EngineCore::end_step() {
  time_ = last_ ? time_limit_ : time_ + dt_;
  ++step_;
}

double EngineCore::kick_damping(double half_dt) const {
  return settling_ ? std::exp(-settling_damping_per_s_ * half_dt) : 1.0;
}

void EngineCore::release_bodies() {
  for (HostRigidBody& b : bodies_) release(b);
}

void EngineCore::hold_bodies() {
  for (HostRigidBody& b : bodies_) hold(b);
}

void EngineCore::kick_bodies(double half_dt) {
  const Vec3<double> gravity{0.0, 0.0, -gravity_};
  for (HostRigidBody& b : bodies_) sph::kick(b, gravity, half_dt);
  // Impulses for the momentum check, with the velocities' half-step weights.
  wall_impulse_ += half_dt * wall_force_;
  double moving_body_mass = 0;
  for (const HostRigidBody& b : bodies_)
    if (b.state.motion == BodyMotion::vertical || b.state.motion == BodyMotion::free) moving_body_mass += b.state.mass;
  gravity_impulse_ += half_dt * (soil_mass_ + moving_body_mass) * gravity;
}

void EngineCore::drift_bodies(double dt) {
  for (HostRigidBody& b : bodies_) sph::drift(b.state, dt);
}

void EngineCore::set_loads(const double* body_sums, const Vec3<double>& wall_particle_sum) {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    bodies_[b].force = {body_sums[6 * b], body_sums[6 * b + 1], body_sums[6 * b + 2]};
    bodies_[b].torque = {body_sums[6 * b + 3], body_sums[6 * b + 4], body_sums[6 * b + 5]};
  }
  wall_force_ = {-wall_particle_sum.x, -wall_particle_sum.y, -wall_particle_sum.z};
}

void EngineCore::set_axial_force_parts(const double* parts) {
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    bodies_[b].axial_force_parts = {parts[3 * b], parts[3 * b + 1], parts[3 * b + 2]};
}

std::vector<BodyDiagnostics> EngineCore::body_diagnostics() const {
  std::vector<BodyDiagnostics> out;
  for (const HostRigidBody& b : bodies_) out.push_back(whole_body(diagnose(b, gravity_)));
  return out;
}

BodyDiagnostics EngineCore::whole_body(BodyDiagnostics d) const {
  // The loads on the computed share, as the whole body's (symmetry.hpp); its motion is the
  // whole body's already.
  d.force = whole_domain_vector(d.force, planes_);
  // Axial parts scale as F_z does: a vector's z component adds up over the planes (symmetry.hpp).
  const double f = planes_.domain_factor();
  AxialForceParts& parts = d.axial_force_parts;
  parts = {f * parts.viscosity, f * parts.artificial_stress, f * parts.repulsion};
  d.torque = whole_domain_axial(d.torque, planes_);
  return d;
}

bool EngineCore::bodies_are_sane() const { return sph::bodies_are_sane(bodies_, runaway_speed_); }

void EngineCore::report_unstable(const ParticleSet& owned, const Scene& scene,
                                 const std::function<InstabilityReport(const InstabilityReport&)>& agree) const {
  if (!agree) report_instability(owned, bodies_, scene, step_, time_);
  throw SimulationUnstable(agree(find_instability(owned, bodies_, scene, step_, time_)));
}

void EngineCore::open_kick(double half_dt) {
  // Dissipated / absorbed energy = minus the work the terms do on the particles.
  accumulated_.viscous_dissipated -= viscous_work_.open(half_dt);
  accumulated_.artificial_stress_work -= artificial_stress_work_.open(half_dt);
}

void EngineCore::close_kick(const PairTermPowers& viscous, const PairTermPowers& artificial_stress, double half_dt,
                            double damping) {
  accumulated_.viscous_dissipated -= viscous_work_.close(viscous, half_dt, damping);
  accumulated_.artificial_stress_work -= artificial_stress_work_.close(artificial_stress, half_dt, damping);
}

EngineState EngineCore::save(const Engine& engine) const {
  EngineState out;
  out.engine = engine.name();
  out.precision = engine.precision();
  out.particle_count = engine.particle_count();
  out.step = step_;
  out.time_s = time_;
  out.dt_s = dt_;
  out.settling = settling_;
  for (const HostRigidBody& b : bodies_) out.bodies.push_back(body_state(b));
  out.accumulated = accumulated_;
  out.wall_force = wall_force_;
  out.wall_impulse = wall_impulse_;
  out.gravity_impulse = gravity_impulse_;
  out.pair_work = {viscous_work_.opening_power_w(), viscous_work_.along_acceleration_w_s(),
                   artificial_stress_work_.opening_power_w(), artificial_stress_work_.along_acceleration_w_s()};
  out.soil_mass_kg = soil_mass_;
  return out;
}

void EngineCore::restore(const EngineState& s) {
  for (std::size_t b = 0; b < bodies_.size(); ++b) restore_body_state(bodies_[b], s.bodies[b]);
  step_ = s.step;
  time_ = s.time_s;
  dt_ = s.dt_s;
  settling_ = s.settling;
  accumulated_ = s.accumulated;
  wall_force_ = s.wall_force;
  wall_impulse_ = s.wall_impulse;
  gravity_impulse_ = s.gravity_impulse;
  viscous_work_.restore(s.pair_work.viscous_opening_power_w, s.pair_work.viscous_along_acceleration_w_s);
  artificial_stress_work_.restore(s.pair_work.artificial_stress_opening_power_w,
                                  s.pair_work.artificial_stress_along_acceleration_w_s);
  soil_mass_ = s.soil_mass_kg;
}

void EngineCore::require_same_decomposition(const EngineState& s, bool decomposed) {
  const bool saved_decomposed = s.data.integers.count("ranks") > 0;
  if (saved_decomposed && !decomposed) {
    const std::string ranks = std::to_string(s.data.integer("ranks"));
    throw std::runtime_error("cannot restore the engine state from " + s.data.source +
                             ": it was saved by a run decomposed over " + ranks +
                             " MPI ranks; continue it with mpirun -np " + ranks + " sph-mpi run --restart DIR");
  }
  if (!saved_decomposed && decomposed)
    throw std::runtime_error("cannot restore the engine state from " + s.data.source +
                             ": it was saved by a run of one process; continue it with sph run --restart DIR");
}

void EngineCore::add_diagnostics(StepDiagnostics& d, double max_speed2) const {
  d.step = step_;
  d.time_s = time_;
  d.dt_s = dt_;
  const EnergyBudget stored = d.energy;  // the engine's sums of the stored energies
  d.energy = accumulated_;
  d.energy.kinetic_soil = stored.kinetic_soil;
  d.energy.gravitational = stored.gravitational;
  d.energy.elastic = stored.elastic;
  add_bodies(d, bodies_, gravity_, max_speed2);
  d.max_speed = std::sqrt(max_speed2);
  d.wall_impulse = wall_impulse_;
  d.gravity_impulse = gravity_impulse_;
  // The whole domain's, from the computed part of a symmetric one (symmetry.hpp).
  if (planes_.count() == 0) return;
  const double f = planes_.domain_factor();
  EnergyBudget& e = d.energy;
  for (double* term : {&e.kinetic_soil, &e.kinetic_bodies, &e.gravitational, &e.elastic, &e.plastic_dissipated,
                       &e.viscous_dissipated, &e.artificial_stress_work, &e.damping_removed, &e.drive_work})
    *term *= f;
  d.momentum = whole_domain_vector(d.momentum, planes_);
  d.wall_impulse = whole_domain_vector(d.wall_impulse, planes_);
  d.gravity_impulse = whole_domain_vector(d.gravity_impulse, planes_);
  for (BodyDiagnostics& b : d.bodies) b = whole_body(b);
}

}  // namespace sph
