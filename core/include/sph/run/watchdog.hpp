#pragma once
// The watchdog (issue 5): both engines end every step with cheap checks fused into loops they
// run anyway (the CPU engine's stress pass and closing kick, the GPU engine's pass A and pass B
// kernels, which raise a flag in the step's reductions), with the pointwise tests of
// sph/physics/state_checks.hpp. When a check fails the engine calls report_instability(), which
// scans the particles on the host with the same tests, names the lowest-id bad particle (or the
// first bad body) and throws SimulationUnstable. The run driver then marks the run FAILED with
// that message and the last good state (the last checkpoint) and writes no summary.json.
//
// Bad: a non-finite position (soil), velocity (soil) or stress (every particle), a density that
// is not finite or not positive (every particle), a soil or body speed above the runaway bound
// resolved_runaway_speed(scene) (run.runaway_speed_m_s; 0: 100 (c_s + the fastest initial body
// speed)), or a non-finite body pose or velocity.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/bodies/host_rigid_body.hpp"
#include "sph/particles/particle_set.hpp"
#include "sph/physics/tensor.hpp"
#include "sph/scene/scene.hpp"

namespace sph {

struct InstabilityReport {
  std::int64_t step = 0;             ///< the step that produced the bad state (1 = the first step)
  double time_s = 0;                 ///< run time after that step
  std::string subject;               ///< "soil particle 1234" or "body 'footpad'"
  std::int64_t particle_id = -1;     ///< generation id (snapshot particle_id); -1 for a body
  int body = -1;                     ///< body index for a body, else -1
  Vec3<double> position, velocity;   ///< of the particle or the body's centre of mass
  std::string problem;               ///< e.g. "its velocity is not finite"
  std::size_t bad_particles = 0;     ///< how many particles fail the checks
  /// What is wrong with the particle named: 0 position, 1 velocity, 2 stress, 3 density, 4
  /// speed (the worst first, as the scan chooses), 5 none (a body, or nothing found).
  int problem_order = 5;
  std::string message;               ///< the whole sentence (describe_instability())
};

class SimulationUnstable : public std::runtime_error {
 public:
  explicit SimulationUnstable(InstabilityReport report)
      : std::runtime_error(report.message), report_(std::move(report)) {}
  const InstabilityReport& report() const { return report_; }

 private:
  InstabilityReport report_;
};

/// True if every body's pose and velocities are finite and its speed is at most max_speed.
bool bodies_are_sane(const std::vector<HostRigidBody>& bodies, double max_speed);

/// True if no particle of `particles` fails the checks (a full scan; the engines use their own
/// fused checks every step and this only where they have no per-step pass, e.g. diagnostics()).
bool particles_are_sane(const ParticleSet& particles, double max_speed);

/// Finds the first bad body, else the lowest-id bad particle, of a state an engine's checks
/// flagged, and throws SimulationUnstable describing it at (step, time_s). If the scan finds
/// none, the report says the engine flagged an unnamed particle.
[[noreturn]] void report_instability(const ParticleSet& particles, const std::vector<HostRigidBody>& bodies,
                                     const Scene& scene, std::int64_t step, double time_s);

/// The scan of report_instability() without the throw (for a decomposed run, whose subdomains
/// each scan their own particles and then agree on the one to name).
InstabilityReport find_instability(const ParticleSet& particles, const std::vector<HostRigidBody>& bodies,
                                   const Scene& scene, std::int64_t step, double time_s);

/// The report's sentence (InstabilityReport::message) from its other fields.
std::string describe_instability(const InstabilityReport& report);

}  // namespace sph
