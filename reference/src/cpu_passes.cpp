// The two neighbour passes of the CPU engine. Each is one OpenMP loop over particles
// (gather: particle i sums over its neighbours, so no write conflicts) calling the shared
// pointwise physics of sph/physics/.
#include <cmath>

#include "block_sums.hpp"
#include "sph/physics/artificial_terms.hpp"
#include "sph/physics/drucker_prager.hpp"
#include "sph/physics/kernels.hpp"
#include "sph/physics/pair_terms.hpp"
#include "sph/physics/state_checks.hpp"
#include "sph/reference/cpu_engine.hpp"

namespace sph::reference {

namespace {

inline bool is_kind(std::uint8_t k, ParticleKind kind) { return k == static_cast<std::uint8_t>(kind); }

}  // namespace

void CpuEngine::pass_velocity_gradient(double dt) {
  const double constrained_modulus = material_.bulk_modulus + 4.0 * material_.shear_modulus / 3.0;
  const double eps_as = scene_.numerics.artificial_stress_epsilon;
  const std::size_t n = p_.size();  // owned and ghosts: the neighbours
  const std::size_t owned = owned_; // the particles updated here
  double sums[2] = {0, 0};  // plastic work; particles failing the watchdog (stress, density)
  std::vector<KinematicRecord>& records = kinematic_records_;
  records.resize(n);
  density_next_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    records[i] = {{p_.x[i], p_.y[i], p_.z[i]}, {p_.vx[i], p_.vy[i], p_.vz[i]}, p_.mass[i], p_.density[i]};
  with_kernel(scene_.numerics.kernel, h_, [&](auto kernel) {
    const double support2 = kernel.support_radius() * kernel.support_radius();
    ordered_block_sums(owned, 2, true, block_partials_, sums, [&](std::size_t first, std::size_t last, double* out) {
    for (std::size_t i = first; i < last; ++i) {
      const KinematicRecord ri = records[i];
      Mat3<double> velocity_gradient;
      double density_rate = 0;
      for (const std::uint32_t* it = neighbours_.begin(i); it != neighbours_.end(i); ++it) {
        const KinematicRecord& rj = records[*it];
        const Vec3<double> x_ij = ri.position - rj.position;
        const double r2 = norm2(x_ij);
        if (r2 >= support2 || r2 == 0.0) continue;
        const Vec3<double> grad_w = kernel.gradient_factor(std::sqrt(r2)) * x_ij;
        accumulate_velocity_gradient(velocity_gradient, density_rate, rj.mass, rj.density, ri.velocity - rj.velocity,
                                     grad_w);
      }
      const double rho_new = p_.density[i] + dt * density_rate;
      density_next_[i] = rho_new;
      const Sym3<double> stress{p_.sxx[i], p_.syy[i], p_.szz[i], p_.sxy[i], p_.syz[i], p_.sxz[i]};
      const StressUpdate<double> u = drucker_prager_update(stress, velocity_gradient, dt, material_);
      p_.sxx[i] = u.stress.xx; p_.syy[i] = u.stress.yy; p_.szz[i] = u.stress.zz;
      p_.sxy[i] = u.stress.xy; p_.syz[i] = u.stress.yz; p_.sxz[i] = u.stress.xz;
      p_.plastic_strain[i] += u.plastic_strain_increment;
      out[0] += p_.mass[i] / p_.density[i] * u.plastic_work_density;
      if (!stress_is_finite(u.stress) || !density_is_sane(rho_new)) out[1] += 1.0;
      const Sym3<double> r = artificial_stress(u.stress, rho_new, eps_as);
      rxx_[i] = r.xx; ryy_[i] = r.yy; rzz_[i] = r.zz; rxy_[i] = r.xy; ryz_[i] = r.yz; rxz_[i] = r.xz;
      sound_speed_[i] = std::sqrt(constrained_modulus / rho_new);
    }
    });
  });
  p_.density.swap(density_next_);  // ghost densities are stale until the next refresh
  global_sum(sums, 2);
  accumulated_.plastic_dissipated += sums[0];
  unstable_ += sums[1];
}

void CpuEngine::pass_momentum() {
  const std::size_t n = p_.size();  // owned and ghosts: the neighbours
  const std::size_t owned = owned_; // the particles accelerated here
  const double g = scene_.numerics.gravity_m_s2;
  const bool walls = options_.track_wall_reaction;
  double totals[2] = {0, 0};  // viscous power, artificial-stress power
  with_kernel(scene_.numerics.kernel, h_, [&](auto kernel) {
    const double support2 = kernel.support_radius() * kernel.support_radius();
    MomentumParameters<double> prm{};
    prm.smoothing_length = h_;
    prm.viscosity_alpha = scene_.numerics.viscosity_alpha;
    prm.viscosity_beta = scene_.numerics.viscosity_beta;
    prm.artificial_stress_exponent = scene_.numerics.artificial_stress_exponent;
    prm.inv_w_dp = 1.0 / kernel.value(dp_);
    std::vector<MomentumRecord>& records = momentum_records_;
    records.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) {
      MomentumRecord& r = records[k];
      r.point.position = {p_.x[k], p_.y[k], p_.z[k]};
      r.point.velocity = {p_.vx[k], p_.vy[k], p_.vz[k]};
      r.point.density = p_.density[k];
      r.point.sound_speed = sound_speed_[k];
      r.point.stress = {p_.sxx[k], p_.syy[k], p_.szz[k], p_.sxy[k], p_.syz[k], p_.sxz[k]};
      r.point.artificial_stress = {rxx_[k], ryy_[k], rzz_[k], rxy_[k], ryz_[k], rxz_[k]};
      r.mass = p_.mass[k];
      r.body_id = p_.body_id[k];
      r.kind = p_.kind[k];
      r.tensile = rxx_[k] != 0.0 || ryy_[k] != 0.0 || rzz_[k] != 0.0 || rxy_[k] != 0.0 || ryz_[k] != 0.0 ||
                  rxz_[k] != 0.0;
    }
    ordered_block_sums(owned, 2, true, block_partials_, totals, [&](std::size_t first, std::size_t last, double* out) {
    for (std::size_t i = first; i < last; ++i) {
      const MomentumRecord& ri = records[i];
      const std::uint8_t ki = ri.kind;
      const bool wall_i = is_kind(ki, ParticleKind::wall);
      if (wall_i && !walls) {
        ax_[i] = ay_[i] = az_[i] = 0.0;
        continue;
      }
      const bool body_i = is_kind(ki, ParticleKind::body);
      Vec3<double> acc{};
      double viscous = 0, as_power = 0;
      for (const std::uint32_t* it = neighbours_.begin(i); it != neighbours_.end(i); ++it) {
        const MomentumRecord& rj = records[*it];
        const std::uint8_t kj = rj.kind;
        // Internal forces of a rigid body cancel; wall-wall pairs move nothing.
        if (body_i && is_kind(kj, ParticleKind::body) && rj.body_id == ri.body_id) continue;
        if (wall_i && is_kind(kj, ParticleKind::wall)) continue;
        const Vec3<double> x_ij = ri.point.position - rj.point.position;
        const double r2 = norm2(x_ij);
        if (r2 >= support2 || r2 == 0.0) continue;
        const double r = std::sqrt(r2);
        const Vec3<double> grad_w = kernel.gradient_factor(r) * x_ij;
        // R_i + R_j = 0 when neither is in tension: W (for F^n) is then not needed.
        const double w = ri.tensile || rj.tensile ? kernel.value(r) : 0.0;
        const MomentumPair<double> pair = momentum_pair(ri.point, rj.point, rj.mass, w, grad_w, prm);
        acc += pair.acceleration;
        viscous += pair.viscous_power;
        as_power += pair.artificial_stress_power;
      }
      // Gravity acts on soil here; bodies get M g in their own equation of motion.
      if (is_kind(ki, ParticleKind::soil)) acc.z -= g;
      ax_[i] = acc.x; ay_[i] = acc.y; az_[i] = acc.z;
      out[0] += ri.mass * viscous;
      out[1] += ri.mass * as_power;
    }
    });
  });
  global_sum(totals, 2);
  viscous_power_total_ = -totals[0];  // dissipated = -(work done on particles)
  as_power_total_ = -totals[1];
}

}  // namespace sph::reference
