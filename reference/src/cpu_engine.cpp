#include "sph/reference/cpu_engine.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <omp.h>

#include "block_sums.hpp"
#include "sph/bodies/body_geometry.hpp"
#include "sph/physics/artificial_terms.hpp"
#include "sph/physics/constitutive/drucker_prager_model.hpp"
#include "sph/physics/state_checks.hpp"
#include "sph/reference/mirror_domain.hpp"
#include "sph/run/engine_state.hpp"
#include "sph/run/watchdog.hpp"

namespace sph::reference {

namespace {

inline bool is_kind(std::uint8_t k, ParticleKind kind) { return k == static_cast<std::uint8_t>(kind); }

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  if (v.empty()) return;
  std::vector<T> out(v.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < order.size(); ++i) out[i] = v[order[i]];
  v.swap(out);
}

}  // namespace

double CpuEngine::bytes_per_particle(double smoothing_length_ratio, double skin_ratio) {
  // State (ParticleSet: 21 arrays of ~8 bytes) + engine arrays (a, R, c, rho_next, built
  // positions, powers: 17 doubles) + permutation scratch, plus the neighbour list:
  // (4 pi / 3) (2 h/dp + skin)^3 entries of 4 bytes on a lattice, with 30 % headroom for
  // compression; plus the copy save_state() makes for a checkpoint (the ParticleSet, a^n and
  // the built positions: 26 arrays, about 207 bytes); plus the symmetric pair loop's sums
  // (VelocityGradientSum, MomentumSum: 22 doubles) and schedule (3 entries of 4 bytes).
  const double state = 21 * 8 + 17 * 8 + 2 * 8 + 207 + 22 * 8 + 12;
  const double reach = 2.0 * smoothing_length_ratio + skin_ratio;
  const double neighbours = 4.18879 * reach * reach * reach * 1.3;
  return state + neighbours * 4.0 + 8.0;
}

CpuEngine::CpuEngine(const Scene& scene, ParticleSet particles, CpuEngineOptions options)
    : scene_(scene), options_(options), p_(std::move(particles)), core_(scene_) {
  if (options_.threads > 0) omp_set_num_threads(options_.threads);
  decomposed_ = options_.domain != nullptr;
  if (scene_.domain.symmetry != DomainSymmetry::none) {
    if (decomposed_)
      throw std::invalid_argument("CPU engine: domain.symmetry " + std::string(to_string(scene_.domain.symmetry)) +
                                  " cannot run decomposed over MPI ranks; run it with sph run");
    mirror_ = std::make_unique<MirrorDomain>(mirror_planes(scene_));
    options_.domain = mirror_.get();
  }
  material_ = derived_material(scene_);
  with_boundary_treatment(scene_.numerics.boundary_treatment, [this](auto b) {
    boundary_elastic_energy_ = boundary_stores_elastic_energy<decltype(b)>();
    extrapolates_boundary_stress_ = extrapolates_stress<decltype(b)>();
  });
  dp_ = scene_.numerics.particle_spacing_m;
  h_ = scene_.smoothing_length_m();
  brute_force_ = scene_.numerics.neighbour_search == NeighbourSearch::brute_force;
  const double runaway_speed = core_.runaway_speed();
  const std::size_t n = p_.size();
  owned_ = n;
  // The watchdog's test of the initial state, before any pass could spread a bad value.
  if (options_.domain) {
    double bad = particles_are_sane(p_, runaway_speed) ? 0.0 : 1.0;
    global_max(&bad, 1);
    if (bad > 0) fail_unstable();
    global_count_ = options_.domain->global_particle_count(n);
  } else if (!particles_are_sane(p_, runaway_speed)) {
    report_instability(p_, {}, scene_, 0, 0.0);
  }
  for (auto* v : {&ax_, &ay_, &az_, &rxx_, &ryy_, &rzz_, &rxy_, &ryz_, &rxz_, &density_next_}) v->assign(n, 0.0);
  double soil_mass = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (is_kind(p_.kind[i], ParticleKind::soil)) soil_mass += p_.mass[i];
  global_sum(&soil_mass, 1);
  core_.set_soil_mass(soil_mass);
  core_.release_bodies();  // the scene's velocity unless the driver holds them for settling
  update_body_particles();
  rebuild_neighbours();
  // Initial state: the stress returned to the yield surface if it is inadmissible (as the GPU
  // engine's first zero-length constitutive pass does), R and c from it, a^0 from a first
  // momentum pass.
  for (std::size_t i = 0; i < owned_; ++i) {
    const Sym3<double> s = DruckerPragerModel::admissible(
        Sym3<double>{p_.sxx[i], p_.syy[i], p_.szz[i], p_.sxy[i], p_.syz[i], p_.sxz[i]}, material_);
    p_.sxx[i] = s.xx; p_.syy[i] = s.yy; p_.szz[i] = s.zz; p_.sxy[i] = s.xy; p_.syz[i] = s.yz; p_.sxz[i] = s.xz;
    const Sym3<double> r = artificial_stress(s, p_.density[i], scene_.numerics.artificial_stress_epsilon);
    rxx_[i] = r.xx; ryy_[i] = r.yy; rzz_[i] = r.zz; rxy_[i] = r.xy; ryz_[i] = r.yz; rxz_[i] = r.xz;
  }
  refresh_ghosts(HaloStage::momentum);
  if (extrapolates_boundary_stress()) {
    pass_boundary_stress();
    refresh_ghosts(HaloStage::momentum);
  }
  pass_momentum();
  reduce_body_forces();
  core_.close_kick(viscous_powers_, artificial_stress_powers_, 0.0, 1.0);  // v^0: no closing kick before
}

void CpuEngine::resize_particles(std::size_t n, std::size_t owned) {
  for_each_particle_field([n](const char*, auto& v) { v.resize(n); });
  density_next_.resize(n);
  owned_ = owned;
}

void CpuEngine::fail_unstable() {
  if (!options_.domain) core_.report_unstable(p_, scene_, nullptr);
  ParticleSet owned = p_;
  owned.resize(owned_);  // the ghosts are other subdomains' to report
  core_.report_unstable(owned, scene_, [this](const InstabilityReport& local) {
    return options_.domain->agree_on_instability(local);
  });
}

CpuEngine::~CpuEngine() = default;

std::string CpuEngine::device_description() const {
  std::ostringstream s;
  s << "CPU, " << omp_get_max_threads() << " OpenMP threads";
  return s.str();
}

void CpuEngine::release_bodies() {
  core_.release_bodies();
  update_body_particles();
}

void CpuEngine::hold_bodies() {
  core_.hold_bodies();
  update_body_particles();
}

void CpuEngine::particle_maxima(double& speed_max2, double& accel_max2) {
  const std::size_t n = owned_;
  double vmax2 = 0, amax2 = 0;
#pragma omp parallel for schedule(static) reduction(max : vmax2, amax2)
  for (std::size_t i = 0; i < n; ++i) {
    if (is_kind(p_.kind[i], ParticleKind::wall)) continue;
    vmax2 = std::max(vmax2, p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]);
    if (is_kind(p_.kind[i], ParticleKind::soil))
      amax2 = std::max(amax2, ax_[i] * ax_[i] + ay_[i] * ay_[i] + az_[i] * az_[i]);
  }
  double m[2] = {vmax2, amax2};
  global_max(m, 2);
  speed_max2 = m[0];
  accel_max2 = m[1];
}

void CpuEngine::kick(double half_dt, bool closing) {
  const std::size_t n = owned_;
  const bool settling = core_.settling();
  const double damping = core_.kick_damping(half_dt);
  const double max_speed2 = core_.runaway_speed() * core_.runaway_speed();
  if (!closing) core_.open_kick(half_dt);
  // sums: kinetic energy removed by the damping; soil particles failing the watchdog (closing kick)
  double sums[2];
  ordered_block_sums(n, 2, false, block_partials_, sums, [&](std::size_t first, std::size_t last, double* out) {
    for (std::size_t i = first; i < last; ++i) {
      if (!is_kind(p_.kind[i], ParticleKind::soil)) continue;
      double vx = p_.vx[i] + half_dt * ax_[i], vy = p_.vy[i] + half_dt * ay_[i], vz = p_.vz[i] + half_dt * az_[i];
      if (settling) {
        const double e0 = vx * vx + vy * vy + vz * vz;
        vx *= damping; vy *= damping; vz *= damping;
        out[0] += 0.5 * p_.mass[i] * (1.0 - damping * damping) * e0;
      }
      p_.vx[i] = vx; p_.vy[i] = vy; p_.vz[i] = vz;
      if (closing && !(speed_is_sane(vx, vy, vz, max_speed2) && finite3(p_.x[i], p_.y[i], p_.z[i]))) out[1] += 1.0;
    }
  });
  global_sum(sums, 2);
  core_.add_damping_removed(sums[0]);
  unstable_ += sums[1];
  core_.kick_bodies(half_dt);
  if (closing) core_.close_kick(viscous_powers_, artificial_stress_powers_, half_dt, damping);
  update_body_particles();
}

void CpuEngine::drift(double dt) {
  const std::size_t n = owned_;  // ghosts get their positions from their owners
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_kind(p_.kind[i], ParticleKind::soil)) continue;
    p_.x[i] += dt * p_.vx[i];
    p_.y[i] += dt * p_.vy[i];
    p_.z[i] += dt * p_.vz[i];
  }
  core_.drift_bodies(dt);
  update_body_particles();
}

void CpuEngine::update_body_particles() {
  const std::vector<HostRigidBody>& bodies = core_.bodies();
  if (bodies.empty()) return;
  const std::size_t n = p_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_kind(p_.kind[i], ParticleKind::body)) continue;
    const RigidBodyState<double>& b = bodies[static_cast<std::size_t>(p_.body_id[i])].state;
    const Vec3<double> r = rotate(b.orientation, Vec3<double>{p_.body_rx[i], p_.body_ry[i], p_.body_rz[i]});
    const Vec3<double> x = b.position + r;
    const Vec3<double> v = point_velocity(b, x);
    p_.x[i] = x.x; p_.y[i] = x.y; p_.z[i] = x.z;
    p_.vx[i] = v.x; p_.vy[i] = v.y; p_.vz[i] = v.z;
  }
}

void CpuEngine::ensure_neighbours() {
  // Valid while no particle has moved more than skin/2 since the build.
  const double half_skin = 0.5 * options_.skin_ratio * dp_;
  const std::size_t n = owned_;
  double max_d2 = 0;
#pragma omp parallel for schedule(static) reduction(max : max_d2)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = p_.x[i] - x_built_[i], dy = p_.y[i] - y_built_[i], dz = p_.z[i] - z_built_[i];
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
  }
  global_max(&max_d2, 1);  // every subdomain rebuilds at the same step
  if (max_d2 > half_skin * half_skin) rebuild_neighbours();
}

void CpuEngine::rebuild_neighbours() {
  const double radius = 2.0 * h_ + options_.skin_ratio * dp_;
  if (options_.domain) {
    resize_particles(owned_, owned_);  // the ghosts go; migrate() may change owned_
    options_.domain->migrate(*this);
  }
  if (options_.sort_particles && !brute_force_) {
    const PositionArrays pos{p_.x.data(), p_.y.data(), p_.z.data(), p_.size()};
    // The cells of the list build (NeighbourList::kCellsPerRadius): its visits then meet
    // neighbours in index order and the lists need no sort.
    const std::vector<std::uint32_t> order =
        spatial_order(pos, CellGrid::covering(pos, radius / static_cast<double>(NeighbourList::kCellsPerRadius)));
    auto apply = [&order](auto& v) { permute(v, order); };
    apply(p_.x); apply(p_.y); apply(p_.z); apply(p_.vx); apply(p_.vy); apply(p_.vz);
    apply(p_.mass); apply(p_.density); apply(p_.sxx); apply(p_.syy); apply(p_.szz);
    apply(p_.sxy); apply(p_.syz); apply(p_.sxz); apply(p_.plastic_strain); apply(p_.kind);
    apply(p_.body_id); apply(p_.id); apply(p_.body_rx); apply(p_.body_ry); apply(p_.body_rz);
    apply(ax_); apply(ay_); apply(az_); apply(rxx_); apply(ryy_); apply(rzz_);
    apply(rxy_); apply(ryz_); apply(rxz_);
  }
  if (options_.domain) options_.domain->build_halo(*this);
  x_built_ = p_.x;
  y_built_ = p_.y;
  z_built_ = p_.z;
  build_list_from_built_positions();
  ++list_builds_;
}

void CpuEngine::build_list_from_built_positions() {
  // Deterministic in (x_built_, the current order): cells from the bounding box, each particle's
  // neighbours sorted by index. restore_state() relies on it.
  const double radius = 2.0 * h_ + options_.skin_ratio * dp_;
  // Lists for the owned particles (all of them without a domain), over owned and ghosts.
  const PositionArrays pos{x_built_.data(), y_built_.data(), z_built_.data(), p_.size()};
  if (brute_force_)
    neighbours_.build_brute_force(pos, radius, owned_);
  else
    neighbours_.build_cell_list(pos, radius, owned_);
  if (symmetric_pairs()) pair_schedule_.build(pos, neighbours_, owned_);
}

void CpuEngine::reduce_body_forces() {
  // F = sum_k m_k a_k over the body's particles (Eqs. 30-31), torque about R0 (Eq. 28).
  const std::vector<HostRigidBody>& bodies = core_.bodies();
  const std::size_t nb = bodies.size();
  const std::size_t n = owned_;
  std::vector<double> sums(nb * 6 + 3, 0.0);  // per body F, tau; then the wall force
  ordered_block_sums(n, sums.size(), false, block_partials_, sums.data(),
                     [&](std::size_t first, std::size_t last, double* s) {
                       for (std::size_t i = first; i < last; ++i) {
                         const std::uint8_t k = p_.kind[i];
                         const Vec3<double> f{p_.mass[i] * ax_[i], p_.mass[i] * ay_[i], p_.mass[i] * az_[i]};
                         if (is_kind(k, ParticleKind::body)) {
                           const std::size_t b = static_cast<std::size_t>(p_.body_id[i]);
                           const Vec3<double> r = Vec3<double>{p_.x[i], p_.y[i], p_.z[i]} - bodies[b].state.position;
                           const Vec3<double> t = cross(r, f);
                           s[6 * b + 0] += f.x; s[6 * b + 1] += f.y; s[6 * b + 2] += f.z;
                           s[6 * b + 3] += t.x; s[6 * b + 4] += t.y; s[6 * b + 5] += t.z;
                         } else if (is_kind(k, ParticleKind::wall)) {
                           s[6 * nb + 0] += f.x; s[6 * nb + 1] += f.y; s[6 * nb + 2] += f.z;
                         }
                       }
                     });
  global_sum(sums.data(), sums.size());
  core_.set_loads(sums.data(), {sums[6 * nb], sums[6 * nb + 1], sums[6 * nb + 2]});
}

void CpuEngine::step(double time_limit) {
  double speed_max2 = 0, accel_max2 = 0;
  particle_maxima(speed_max2, accel_max2);
  const double dt = core_.begin_step(speed_max2, accel_max2, time_limit);
  unstable_ = 0;
  kick(0.5 * dt, false);
  drift(0.5 * dt);
  ensure_neighbours();
  refresh_ghosts(HaloStage::velocity_gradient);
  pass_velocity_gradient(dt);
  drift(0.5 * dt);
  ensure_neighbours();
  refresh_ghosts(HaloStage::momentum);
  if (extrapolates_boundary_stress()) {
    pass_boundary_stress();
    refresh_ghosts(HaloStage::momentum);
  }
  pass_momentum();
  reduce_body_forces();
  kick(0.5 * dt, true);
  core_.end_step();
  if (unstable_ > 0 || !core_.bodies_are_sane()) fail_unstable();
}

StepDiagnostics CpuEngine::diagnostics() {
  StepDiagnostics d;
  const double g = scene_.numerics.gravity_m_s2;
  const std::size_t n = owned_;
  double vmax2 = 0;
  // sums: kinetic, gravitational, elastic energy, momentum x y z; particles failing the watchdog
  // (only a state no step has checked yet can hold one: the initial state)
  double sums[7];
  const double max_speed2 = core_.runaway_speed() * core_.runaway_speed();
  ordered_block_sums(n, 7, false, block_partials_, sums, [&](std::size_t first, std::size_t last, double* out) {
    double local_vmax2 = 0;
    for (std::size_t i = first; i < last; ++i) {
      const Sym3<double> s{p_.sxx[i], p_.syy[i], p_.szz[i], p_.sxy[i], p_.syz[i], p_.sxz[i]};
      if (boundary_elastic_energy_ || is_kind(p_.kind[i], ParticleKind::soil))
        out[2] += p_.mass[i] / p_.density[i] * DruckerPragerModel::elastic_energy(s, material_);
      if (!stress_is_finite(s) || !density_is_sane(p_.density[i])) out[6] += 1.0;
      if (!is_kind(p_.kind[i], ParticleKind::soil)) continue;
      const double v2 = p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i];
      if (!(speed_is_sane(p_.vx[i], p_.vy[i], p_.vz[i], max_speed2) && finite3(p_.x[i], p_.y[i], p_.z[i])))
        out[6] += 1.0;
      out[0] += 0.5 * p_.mass[i] * v2;
      out[1] += p_.mass[i] * g * p_.z[i];
      out[3] += p_.mass[i] * p_.vx[i];
      out[4] += p_.mass[i] * p_.vy[i];
      out[5] += p_.mass[i] * p_.vz[i];
      local_vmax2 = std::max(local_vmax2, v2);
    }
#pragma omp critical(cpu_engine_vmax)
    vmax2 = std::max(vmax2, local_vmax2);
  });
  global_sum(sums, 7);
  global_max(&vmax2, 1);
  if (sums[6] > 0 || !core_.bodies_are_sane()) fail_unstable();
  d.energy.kinetic_soil = sums[0];
  d.energy.gravitational = sums[1];
  d.energy.elastic = sums[2];
  d.momentum = {sums[3], sums[4], sums[5]};
  core_.add_diagnostics(d, vmax2);
  return d;
}

std::vector<BodyDiagnostics> CpuEngine::body_diagnostics() { return core_.body_diagnostics(); }

void CpuEngine::copy_particles(ParticleSet& out) {
  out = p_;
  out.resize(owned_);  // with a domain, the owned particles only: each appears in one subdomain's output
}

void CpuEngine::save_state(EngineState& out) {
  out = core_.save(*this);
  if (!options_.domain) {
    save_particle_state(out.data);
    return;
  }
  // A subdomain: its own arrays (owned and ghosts, in its order) and values, which the domain
  // gathers with every other subdomain's (and its own state) into one record.
  StateRecord local;
  save_particle_state(local);
  local.set_integer("owned_count", static_cast<std::int64_t>(owned_));
  options_.domain->gather_state(local, out.data);
}

void CpuEngine::save_particle_state(StateRecord& r) const {
  for_each_set_field(p_, [&r](const char* name, const auto& v) { r.set_array(name, v); });
  r.set_array("ax", ax_);
  r.set_array("ay", ay_);
  r.set_array("az", az_);
  r.set_array("x_built", x_built_);
  r.set_array("y_built", y_built_);
  r.set_array("z_built", z_built_);
  r.set_integer("neighbour_list_builds", static_cast<std::int64_t>(list_builds_));
  r.set_real("option_skin_ratio", options_.skin_ratio);
  r.set_integer("option_sort_particles", options_.sort_particles ? 1 : 0);
  r.set_integer("option_track_wall_reaction", options_.track_wall_reaction ? 1 : 0);
}

void CpuEngine::restore_state(const EngineState& s) {
  require_compatible(s, name(), precision(), particle_count(), core_.bodies().size());
  EngineCore::require_same_decomposition(s, decomposed_);
  // A subdomain's part of the gathered record (the domain takes its own state from it).
  const StateRecord local = options_.domain ? options_.domain->scatter_state(s.data) : StateRecord{};
  const StateRecord& r = options_.domain ? local : s.data;
  // The list's radius and order depend on these: a state saved with others cannot continue exactly.
  if (r.real("option_skin_ratio") != options_.skin_ratio ||
      r.integer("option_sort_particles") != (options_.sort_particles ? 1 : 0) ||
      r.integer("option_track_wall_reaction") != (options_.track_wall_reaction ? 1 : 0))
    throw std::runtime_error("cannot restore the engine state from " + r.source +
                             ": it was saved with other CPU engine options (skin ratio, sorting or wall reactions)");
  // Read everything before changing anything: a bad state leaves the engine as it was.
  const std::size_t n = options_.domain ? r.rows_of("x") : p_.size();
  const std::size_t owned = options_.domain ? static_cast<std::size_t>(r.integer("owned_count")) : n;
  if (owned > n) throw std::runtime_error("cannot restore the engine state from " + r.source + ": owned_count > particles");
  ParticleSet p;
  p.resize(n);
  for_each_set_field(p, [&](const char* name, auto& v) { r.get_array(name, v.data(), n); });
  std::vector<double> a[3], built[3];
  const char* a_names[3] = {"ax", "ay", "az"};
  const char* built_names[3] = {"x_built", "y_built", "z_built"};
  for (int c = 0; c < 3; ++c) {
    a[c] = r.array<double>(a_names[c], n);
    built[c] = r.array<double>(built_names[c], n);
  }
  const auto builds = static_cast<std::size_t>(r.integer("neighbour_list_builds"));

  p_ = std::move(p);
  ax_ = std::move(a[0]); ay_ = std::move(a[1]); az_ = std::move(a[2]);
  x_built_ = std::move(built[0]); y_built_ = std::move(built[1]); z_built_ = std::move(built[2]);
  resize_particles(n, owned);  // R and the scratch to the saved size (each step rewrites them first)
  core_.restore(s);
  list_builds_ = builds;
  build_list_from_built_positions();
}

}  // namespace sph::reference
