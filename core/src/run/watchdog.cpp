// The host side of the watchdog (watchdog.hpp): the scan that names the bad particle.
#include "sph/run/watchdog.hpp"

#include <cmath>
#include <sstream>

#include "sph/particles/particle_kind.hpp"
#include "sph/physics/state_checks.hpp"

namespace sph {

namespace {

bool is_soil(std::uint8_t k) { return k == static_cast<std::uint8_t>(ParticleKind::soil); }

const char* kind_name(std::uint8_t k) {
  switch (static_cast<ParticleKind>(k)) {
    case ParticleKind::soil: return "soil";
    case ParticleKind::wall: return "wall";
    case ParticleKind::body: return "body";
  }
  return "unknown";
}

std::string vec_text(const Vec3<double>& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

std::string speed_problem(double speed, double max_speed) {
  std::ostringstream s;
  s.precision(4);
  s << "its speed " << speed << " m/s is above the runaway bound " << max_speed << " m/s (run.runaway_speed_m_s)";
  return s.str();
}

/// What is wrong with particle i: its rank (0 position, 1 velocity, 2 stress, 3 density, 4
/// speed; kNone if it passes) and the text. A bad value spreads to the neighbours within the
/// step (a NaN velocity makes the particle's position NaN in the drift and its neighbours'
/// stresses and velocities NaN in the passes), so the report names the worst rank first: the
/// particle where it started, more often than not.
constexpr int kNone = 5;

int particle_rank(const ParticleSet& p, std::size_t i, double max_speed) {
  const bool soil = is_soil(p.kind[i]);
  if (soil && !finite3(p.x[i], p.y[i], p.z[i])) return 0;
  if (soil && !finite3(p.vx[i], p.vy[i], p.vz[i])) return 1;
  if (!stress_is_finite(Sym3<double>{p.sxx[i], p.syy[i], p.szz[i], p.sxy[i], p.syz[i], p.sxz[i]})) return 2;
  if (!density_is_sane(p.density[i])) return 3;
  if (soil && !speed_is_sane(p.vx[i], p.vy[i], p.vz[i], max_speed * max_speed)) return 4;
  return kNone;
}

std::string particle_problem(const ParticleSet& p, std::size_t i, double max_speed) {
  std::ostringstream s;
  switch (particle_rank(p, i, max_speed)) {
    case 0: return "its position is not finite";
    case 1: return "its velocity is not finite";
    case 2:
      s << "its stress (" << p.sxx[i] << ", " << p.syy[i] << ", " << p.szz[i] << ", " << p.sxy[i] << ", " << p.syz[i]
        << ", " << p.sxz[i] << ") Pa is not finite";
      return s.str();
    case 3:
      s << "its density " << p.density[i] << " kg/m^3 is not finite or not positive";
      return s.str();
    case 4: return speed_problem(std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]), max_speed);
    default: return "";
  }
}

std::string body_problem(const HostRigidBody& b, double max_speed) {
  const RigidBodyState<double>& s = b.state;
  if (!finite3(s.position.x, s.position.y, s.position.z) ||
      !(std::isfinite(s.orientation.w) && finite3(s.orientation.x, s.orientation.y, s.orientation.z)))
    return "its pose is not finite";
  if (!finite3(s.velocity.x, s.velocity.y, s.velocity.z) ||
      !finite3(s.angular_velocity.x, s.angular_velocity.y, s.angular_velocity.z))
    return "its velocity is not finite";
  if (!speed_is_sane(s.velocity.x, s.velocity.y, s.velocity.z, max_speed * max_speed))
    return speed_problem(norm(s.velocity), max_speed);
  return "";
}

}  // namespace

bool bodies_are_sane(const std::vector<HostRigidBody>& bodies, double max_speed) {
  for (const HostRigidBody& b : bodies)
    if (!body_problem(b, max_speed).empty()) return false;
  return true;
}

bool particles_are_sane(const ParticleSet& p, double max_speed) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (particle_rank(p, i, max_speed) != kNone) return false;
  return true;
}

InstabilityReport find_instability(const ParticleSet& p, const std::vector<HostRigidBody>& bodies, const Scene& scene,
                                   std::int64_t step, double time_s) {
  const double max_speed = resolved_runaway_speed(scene);
  InstabilityReport r;
  r.step = step;
  r.time_s = time_s;
  // Every bad particle is counted; the one named has the worst rank and, among those, the lowest
  // generation id (the same whatever the engine's storage order).
  std::size_t first = p.size();
  int first_rank = kNone;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int rank = particle_rank(p, i, max_speed);
    if (rank == kNone) continue;
    ++r.bad_particles;
    if (rank < first_rank || (rank == first_rank && p.id[i] < p.id[first])) {
      first = i;
      first_rank = rank;
    }
  }
  for (std::size_t b = 0; b < bodies.size() && r.subject.empty(); ++b) {
    const std::string problem = body_problem(bodies[b], max_speed);
    if (problem.empty()) continue;
    r.subject = "body '" + (b < scene.bodies.size() ? scene.bodies[b].name : std::to_string(b)) + "'";
    r.body = static_cast<int>(b);
    r.position = bodies[b].state.position;
    r.velocity = bodies[b].state.velocity;
    r.problem = problem;
  }
  if (r.subject.empty() && first < p.size()) {
    r.particle_id = p.id[first];
    r.subject = std::string(kind_name(p.kind[first])) + " particle " + std::to_string(r.particle_id) +
                " (generation id)";
    r.position = {p.x[first], p.y[first], p.z[first]};
    r.velocity = {p.vx[first], p.vy[first], p.vz[first]};
    r.problem = particle_problem(p, first, max_speed);
    r.problem_order = first_rank;
  }
  r.message = describe_instability(r);
  return r;
}

std::string describe_instability(const InstabilityReport& r) {
  std::ostringstream m;
  m.precision(9);
  m << "the simulation became unstable at step " << r.step << " (run time " << r.time_s << " s): ";
  if (r.subject.empty()) {
    m << "the engine flagged a particle whose state the host scan no longer sees as bad";
  } else {
    m << r.subject << " at " << vec_text(r.position) << " m, velocity " << vec_text(r.velocity) << " m/s: "
      << r.problem;
  }
  m << "; " << r.bad_particles << (r.bad_particles == 1 ? " particle fails" : " particles fail")
    << " the checks. Reduce numerics.cfl_number or numerics.force_time_step_factor";
  if (r.problem.find("runaway bound") != std::string::npos)
    m << " (or, if such speeds are physical here, raise run.runaway_speed_m_s)";
  return m.str();
}

void report_instability(const ParticleSet& p, const std::vector<HostRigidBody>& bodies, const Scene& scene,
                        std::int64_t step, double time_s) {
  throw SimulationUnstable(find_instability(p, bodies, scene, step, time_s));
}

}  // namespace sph
