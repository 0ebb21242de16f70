#pragma once
// The interface the run driver (run_driver.hpp) uses to advance an engine and read its
// results. Each engine (reference/ on the CPU, solver/ on the GPU) implements it with its
// own storage, neighbour search, loops, reductions and time loop.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sph/particles/particle_set.hpp"
#include "sph/physics/rigid_body.hpp"
#include "sph/physics/tensor.hpp"

namespace sph {

struct EngineState;  // engine_state.hpp

/// Energy terms of the whole system (J). Stored energies are state functions; the
/// dissipated/work terms are accumulated since t = 0 (start of the run, settling included).
struct EnergyBudget {
  double kinetic_soil = 0;         ///< sum 1/2 m v^2 over soil particles
  double kinetic_bodies = 0;       ///< 1/2 M V^2 + 1/2 Omega . I Omega
  double gravitational = 0;        ///< sum m g z (soil) + M g z_com (bodies)
  double elastic = 0;              ///< sum (m/rho) [J2/(2G) + I1^2/(18K)] over soil, wall and body particles
  double plastic_dissipated = 0;   ///< accumulated plastic work
  double viscous_dissipated = 0;   ///< accumulated artificial-viscosity dissipation
  double artificial_stress_work = 0;  ///< accumulated work of the artificial stress (may be +/-)
  double damping_removed = 0;      ///< kinetic energy removed by settling damping
  double drive_work = 0;           ///< work done on the system by the drives of prescribed bodies
  /// Conserved in exact arithmetic: the energy held and dissipated, less what drives put in.
  double total() const {
    return kinetic_soil + kinetic_bodies + gravitational + elastic + plastic_dissipated + viscous_dissipated +
           artificial_stress_work + damping_removed - drive_work;
  }
};

/// A body's axial force F_z split by the terms of the momentum equation (16) that carry it
/// (issue 17 item 4): the parts of the artificial viscosity (-m_j Pi_ij gradW), of the artificial
/// stress (m_j F^n (R_i + R_j) gradW) and of the repulsive layer (boundary/repulsive_layer.hpp),
/// each a sum of m_k a_k,z over the body's particles as F_z is (Eqs. 30-31). The stress part,
/// m_j (sigma_i + sigma_j)/(rho_i rho_j) gradW, is the rest: stress() = F_z minus the three.
struct AxialForceParts {
  double viscosity = 0, artificial_stress = 0, repulsion = 0;
  double stress(double axial_force) const { return axial_force - viscosity - artificial_stress - repulsion; }
};

struct BodyDiagnostics {
  Vec3<double> position;          ///< centre of mass (m)
  Vec3<double> velocity;          ///< (m/s)
  Vec3<double> acceleration;      ///< dV/dt at the end of the step, gravity included (m/s^2)
  Vec3<double> force;             ///< force of soil and walls on the body, Eqs. (30)-(31) (N)
  Vec3<double> torque;            ///< about the centre of mass (N m)
  AxialForceParts axial_force_parts;  ///< force.z by term (N)
  Vec3<double> angular_velocity;  ///< world frame (rad/s)
  Quaternion<double> orientation;
  double lowest_point_z = 0;      ///< lowest world z of the body geometry (m)
};

struct StepDiagnostics {
  std::int64_t step = 0;
  double time_s = 0;              ///< time since the start of the run (settling included)
  double dt_s = 0;                ///< last step size
  double max_speed = 0;           ///< max |v| over moving particles
  std::vector<BodyDiagnostics> bodies;
  EnergyBudget energy;
  Vec3<double> momentum;          ///< sum m v (soil) + M V (bodies)
  Vec3<double> wall_impulse;      ///< accumulated impulse of the walls on the rest (if tracked)
  Vec3<double> gravity_impulse;   ///< accumulated impulse of gravity on soil and bodies
};

/// The step that ends at `time_limit` when a step of `dt` from `time` would pass it (Engine::step).
inline double step_within(double time, double dt, double time_limit) {
  return time + dt >= time_limit ? time_limit - time : dt;
}

class Engine {
 public:
  virtual ~Engine() = default;
  /// One time step of the stable size (SPEC 1), cut short where it would pass `time_limit`:
  /// then the step ends with time() == time_limit exactly, so that a run stops at its end time
  /// (and bodies are released at the end of settling) rather than up to a step after it. Every
  /// step ends with the watchdog (watchdog.hpp): a non-finite position, velocity, stress or
  /// density, a non-positive density, or a speed above the runaway bound (Scene
  /// run.runaway_speed_m_s) throws SimulationUnstable naming the step and the particle.
  virtual void step(double time_limit) = 0;
  /// One time step of the stable size.
  void step() { step(std::numeric_limits<double>::infinity()); }
  /// Diagnostics of the current state (computes energy reductions; not free).
  virtual StepDiagnostics diagnostics() = 0;
  /// Just the bodies' state and forces (cheap; the driver reads it every step).
  virtual std::vector<BodyDiagnostics> body_diagnostics() = 0;
  /// Copies the current particles (double, generation order not guaranteed) into `out`.
  virtual void copy_particles(ParticleSet& out) = 0;
  /// Switches bodies from held (settling) to their scene motion with their initial velocity.
  virtual void release_bodies() = 0;
  /// Holds every body in place at rest (during settling).
  virtual void hold_bodies() = 0;
  /// Settling damping on/off (damping rate from the scene).
  virtual void set_settling(bool on) = 0;
  /// Everything an exact continuation needs (engine_state.hpp: the common part, and the
  /// engine's own part as each engine documents it). Called between steps.
  virtual void save_state(EngineState& out) = 0;
  /// Continues from a state saved by an engine of the same kind and precision built from the
  /// same scene with the same options: afterwards step() does what the saving engine's next
  /// step() would have done. Throws std::runtime_error naming what does not match.
  virtual void restore_state(const EngineState& state) = 0;

  virtual double time() const = 0;
  virtual std::int64_t step_count() const = 0;
  virtual std::size_t particle_count() const = 0;
  virtual std::string name() const = 0;       ///< "cpu-reference" or "gpu"
  virtual std::string precision() const = 0;  ///< "float64" / "float32"
  virtual std::string device_description() const = 0;
};

}  // namespace sph
