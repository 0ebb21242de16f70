// The two neighbour passes of the CPU engine. Each is one OpenMP loop over particles
// (gather: particle i sums over its neighbours, so no write conflicts) calling the shared
// pointwise physics of sph/physics/ through the run's Formulation (formulation.hpp): its
// kernel, its constitutive model and its boundary treatment.
#include <cmath>

#include "block_sums.hpp"
#include "support_batches.hpp"
#include "sph/reference/pair_schedule.hpp"
#include "sph/physics/artificial_terms.hpp"
#include "sph/physics/formulation.hpp"
#include "sph/physics/pair_terms.hpp"
#include "sph/physics/state_checks.hpp"
#include "sph/reference/cpu_engine.hpp"

namespace sph::reference {

namespace {

inline bool is_kind(std::uint8_t k, ParticleKind kind) { return k == static_cast<std::uint8_t>(kind); }

template <class F>
void with_run_formulation(const Scene& scene, bool specialise, double h, F&& f) {
  with_formulation(scene.numerics.kernel, scene.material.constitutive_model, scene.numerics.boundary_treatment,
                   formulation_terms(scene, specialise), h, std::forward<F>(f));
}

}  // namespace

void CpuEngine::pass_velocity_gradient(double dt) {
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
  with_run_formulation(scene_, options_.specialise_terms, h_, [&](auto form) {
    using Form = decltype(form);
    using Boundary = typename Form::Boundary;
    using Model = typename Form::Model;
    const auto& kernel = form.kernel;
    const double support2 = kernel.support_radius() * kernel.support_radius();
    const BoundaryParameters<double> boundary = core_.boundary_parameters();
    // The stress update of particle i from its velocity gradient and density rate (Eqs. 15, 21-24).
    auto update = [&](std::size_t i, const Mat3<double>& velocity_gradient, double density_rate, double* out) {
      const PairSide side_i{p_.kind[i], p_.body_id[i]};
      double rho_new = p_.density[i] + dt * density_rate;
      const StressUpdate<double> u = particle_stress_update<Boundary, Model>(
          side_i, Sym3<double>{p_.sxx[i], p_.syy[i], p_.szz[i], p_.sxy[i], p_.syz[i], p_.sxz[i]}, velocity_gradient, dt,
          material_, boundary, rho_new);
      density_next_[i] = rho_new;
      const Sym3<double>& stress = u.stress;
      p_.sxx[i] = stress.xx; p_.syy[i] = stress.yy; p_.szz[i] = stress.zz;
      p_.sxy[i] = stress.xy; p_.syz[i] = stress.yz; p_.sxz[i] = stress.xz;
      p_.plastic_strain[i] += u.plastic_strain_increment;
      out[0] += p_.mass[i] / p_.density[i] * u.plastic_work_density;
      if (!stress_is_finite(stress) || !density_is_sane(rho_new)) out[1] += 1.0;
      const Sym3<double> r = Form::artificial_stress ? artificial_stress(stress, rho_new, eps_as) : Sym3<double>{};
      rxx_[i] = r.xx; ryy_[i] = r.yy; rzz_[i] = r.zz; rxy_[i] = r.xy; ryz_[i] = r.yz; rxz_[i] = r.xz;
    };
    if (symmetric_pairs()) {
      // Each pair once (pair_schedule.hpp): j's term is i's with the masses swapped and v_ij,
      // gradW negated, exactly the term a gather over j's neighbours computes.
      std::vector<VelocityGradientSum>& acc = velocity_gradient_sums_;
      acc.assign(owned, VelocityGradientSum{});
      pair_schedule_.for_each_pair(neighbours_, [&](std::size_t i, const std::uint32_t* first, const std::uint32_t* last) {
        const KinematicRecord ri = records[i];
        const PairSide side_i{p_.kind[i], p_.body_id[i]};
        VelocityGradientSum own;
        for_each_in_support(first, last, ri.position, [&](std::uint32_t j) { return records[j].position; }, kernel,
                            support2, [&](std::uint32_t j, const Vec3<double>& x_ij, double, double gradient_factor) {
          const KinematicRecord& rj = records[j];
          const PairSide side_j{p_.kind[j], p_.body_id[j]};
          const bool to_i = Boundary::in_strain_rate(side_i, [&] { return side_j; });
          const bool to_j = j < owned && Boundary::in_strain_rate(side_j, [&] { return side_i; });
          if (!to_i && !to_j) return;
          const Vec3<double> grad_w = gradient_factor * x_ij;
          const Vec3<double> v_ij = ri.velocity - rj.velocity;
          if (to_i) accumulate_velocity_gradient(own.velocity_gradient, own.density_rate, rj.mass, rj.density, v_ij, grad_w);
          if (to_j)
            accumulate_velocity_gradient(acc[j].velocity_gradient, acc[j].density_rate, ri.mass, ri.density, -v_ij,
                                         -grad_w);
        });
        acc[i] += own;
      });
      ordered_block_sums(owned, 2, false, block_partials_, sums, [&](std::size_t first, std::size_t last, double* out) {
        for (std::size_t i = first; i < last; ++i) update(i, acc[i].velocity_gradient, acc[i].density_rate, out);
      });
    } else {
      ordered_block_sums(owned, 2, true, block_partials_, sums, [&](std::size_t first, std::size_t last, double* out) {
        for (std::size_t i = first; i < last; ++i) {
          const KinematicRecord ri = records[i];
          const PairSide side_i{p_.kind[i], p_.body_id[i]};
          Mat3<double> velocity_gradient;
          double density_rate = 0;
          for (const std::uint32_t* it = neighbours_.begin(i); it != neighbours_.end(i); ++it) {
            const KinematicRecord& rj = records[*it];
            const Vec3<double> x_ij = ri.position - rj.position;
            const double r2 = norm2(x_ij);
            if (r2 >= support2 || r2 == 0.0) continue;
            if (!Boundary::in_strain_rate(side_i, [&] { return PairSide{p_.kind[*it], p_.body_id[*it]}; })) continue;
            const Vec3<double> grad_w = kernel.gradient_factor(std::sqrt(r2)) * x_ij;
            accumulate_velocity_gradient(velocity_gradient, density_rate, rj.mass, rj.density,
                                         ri.velocity - rj.velocity, grad_w);
          }
          update(i, velocity_gradient, density_rate, out);
        }
      });
    }
  });
  p_.density.swap(density_next_);  // ghost densities are stale until the next refresh
  global_sum(sums, 2);
  core_.add_plastic_work(sums[0]);
  unstable_ += sums[1];
}

void CpuEngine::pass_momentum() {
  const std::size_t n = p_.size();  // owned and ghosts: the neighbours
  const std::size_t owned = owned_; // the particles accelerated here
  const double g = scene_.numerics.gravity_m_s2;
  const bool walls = options_.track_wall_reaction;
  const double sound_speed = core_.viscosity_sound_speed();  // one c_s for every pair (SPEC 1; engine_core.hpp)
  // P and Q of the viscous and the artificial-stress terms (pair_term_work.hpp), then each
  // body's axial force parts (AxialForceParts: viscosity, artificial stress, repulsion)
  const std::size_t body_count = core_.bodies().size();
  std::vector<double> totals(4 + 3 * body_count, 0.0);
  with_run_formulation(scene_, options_.specialise_terms, h_, [&](auto form) {
    using Form = decltype(form);
    using Boundary = typename Form::Boundary;
    const auto& kernel = form.kernel;
    const double support2 = kernel.support_radius() * kernel.support_radius();
    MomentumParameters<double> prm{};
    prm.smoothing_length = h_;
    prm.viscosity_alpha = scene_.numerics.viscosity_alpha;
    prm.viscosity_beta = scene_.numerics.viscosity_beta;
    prm.artificial_stress_exponent = scene_.numerics.artificial_stress_exponent;
    prm.inv_w_dp = 1.0 / kernel.value(dp_);
    prm.repulsion_strength = scene_.numerics.boundary_repulsion_strength_m2_s2;
    prm.repulsion_range = scene_.numerics.boundary_repulsion_range_dp * dp_;
    std::vector<MomentumRecord>& records = momentum_records_;
    records.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) {
      MomentumRecord& r = records[k];
      r.point.position = {p_.x[k], p_.y[k], p_.z[k]};
      r.point.velocity = {p_.vx[k], p_.vy[k], p_.vz[k]};
      r.point.density = p_.density[k];
      r.point.sound_speed = sound_speed;
      r.point.stress = {p_.sxx[k], p_.syy[k], p_.szz[k], p_.sxy[k], p_.syz[k], p_.sxz[k]};
      r.point.artificial_stress = {rxx_[k], ryy_[k], rzz_[k], rxy_[k], ryz_[k], rxz_[k]};
      r.mass = p_.mass[k];
      r.body_id = p_.body_id[k];
      r.kind = p_.kind[k];
      r.tensile = rxx_[k] != 0.0 || ryy_[k] != 0.0 || rzz_[k] != 0.0 || rxy_[k] != 0.0 || ryz_[k] != 0.0 ||
                  rxz_[k] != 0.0;
    }
    auto skipped = [&](const MomentumRecord& r) { return r.kind == static_cast<std::uint8_t>(ParticleKind::wall) && !walls; };
    // a_i from its sums: gravity on soil (bodies get M g in their own equation of motion), and
    // the shares of the step's reductions; a = 0 for walls when their reactions are not tracked.
    auto finish = [&](std::size_t i, MomentumSum sum, double* out) {
      const MomentumRecord& ri = records[i];
      if (skipped(ri)) {
        ax_[i] = ay_[i] = az_[i] = 0.0;
        return;
      }
      const PairSide side_i{ri.kind, ri.body_id};
      if (side_i.is(ParticleKind::soil)) sum.acceleration.z -= g;
      const Vec3<double>& acc = sum.acceleration;
      ax_[i] = acc.x; ay_[i] = acc.y; az_[i] = acc.z;
      out[0] += ri.mass * dot(ri.point.velocity, sum.viscous);
      out[2] += ri.mass * dot(ri.point.velocity, sum.artificial_stress);
      if (side_i.is(ParticleKind::soil)) {
        out[1] += ri.mass * dot(acc, sum.viscous);
        out[3] += ri.mass * dot(acc, sum.artificial_stress);
      } else if (side_i.is(ParticleKind::body)) {
        double* parts = out + 4 + 3 * static_cast<std::size_t>(ri.body_id);
        parts[0] += ri.mass * sum.viscous.z;
        parts[1] += ri.mass * sum.artificial_stress.z;
        parts[2] += ri.mass * sum.repulsion.z;
      }
    };
    if (symmetric_pairs()) {
      // Each pair once (pair_schedule.hpp): j's terms are i's with the masses swapped and gradW
      // negated (MomentumPairShared, pair_terms.hpp), exactly what a gather over j's neighbours adds.
      std::vector<MomentumSum>& acc = momentum_sums_;
      acc.assign(owned, MomentumSum{});
      const bool repulsion = prm.repulsion_strength > 0.0;  // the repulsive layer is on
      pair_schedule_.for_each_pair(neighbours_, [&](std::size_t i, const std::uint32_t* first, const std::uint32_t* last) {
        const MomentumRecord& ri = records[i];
        const PairSide side_i{ri.kind, ri.body_id};
        const bool skip_i = skipped(ri);
        MomentumSum own;
        for_each_in_support(first, last, ri.point.position, [&](std::uint32_t j) { return records[j].point.position; },
                            kernel, support2,
                            [&](std::uint32_t j, const Vec3<double>& x_ij, double r, double gradient_factor) {
          const MomentumRecord& rj = records[j];
          const PairSide side_j{rj.kind, rj.body_id};
          const bool to_i = !skip_i && Boundary::in_momentum(side_i, [&] { return side_j; });
          const bool to_j = j < owned && !skipped(rj) && Boundary::in_momentum(side_j, [&] { return side_i; });
          if (!to_i && !to_j) return;
          const Vec3<double> grad_w = gradient_factor * x_ij;
          MomentumPoint<double> point_i = ri.point, point_j = rj.point;
          Boundary::present(side_i, point_i, side_j, point_j);
          // R_i + R_j = 0 when neither is in tension: the R term is then exactly zero, not computed.
          const bool tensile = Form::artificial_stress && (ri.tensile || rj.tensile);
          const MomentumPairShared<double> pair =
              tensile ? momentum_pair_shared<double, true>(point_i, point_j, kernel.value(r), prm)
                      : momentum_pair_shared<double, false>(point_i, point_j, 0.0, prm);
          const Vec3<double> bracket_grad_w = mul(pair.bracket, grad_w);
          const Vec3<double> r_grad_w = tensile ? mul(pair.artificial_stress_sum, grad_w) : Vec3<double>{};
          if (to_i) {
            own.acceleration += rj.mass * bracket_grad_w;
            own.viscous += (-rj.mass * pair.viscosity) * grad_w;
            if (tensile) own.artificial_stress += (rj.mass * pair.artificial_stress_factor) * r_grad_w;
            if (repulsion) {
              const Vec3<double> extra = Boundary::extra_acceleration(side_i, side_j, x_ij, r, ri.mass, rj.mass, prm);
              own.acceleration += extra;
              own.repulsion += extra;
            }
          }
          if (to_j) {
            MomentumSum& sj = acc[j];
            sj.acceleration += -(ri.mass * bracket_grad_w);
            sj.viscous += (ri.mass * pair.viscosity) * grad_w;
            if (tensile) sj.artificial_stress += -((ri.mass * pair.artificial_stress_factor) * r_grad_w);
            if (repulsion) {
              const Vec3<double> extra = Boundary::extra_acceleration(side_j, side_i, -x_ij, r, rj.mass, ri.mass, prm);
              sj.acceleration += extra;
              sj.repulsion += extra;
            }
          }
        });
        acc[i] += own;
      });
      ordered_block_sums(owned, totals.size(), false, block_partials_, totals.data(),
                         [&](std::size_t first, std::size_t last, double* out) {
                           for (std::size_t i = first; i < last; ++i) finish(i, acc[i], out);
                         });
    } else {
      ordered_block_sums(owned, totals.size(), true, block_partials_, totals.data(),
                         [&](std::size_t first, std::size_t last, double* out) {
        for (std::size_t i = first; i < last; ++i) {
          const MomentumRecord& ri = records[i];
          const PairSide side_i{ri.kind, ri.body_id};
          MomentumSum sum;
          if (skipped(ri)) {  // no pair terms: finish() sets a = 0
            finish(i, sum, out);
            continue;
          }
          for (const std::uint32_t* it = neighbours_.begin(i); it != neighbours_.end(i); ++it) {
            const MomentumRecord& rj = records[*it];
            const PairSide side_j{rj.kind, rj.body_id};
            if (!Boundary::in_momentum(side_i, [&] { return side_j; })) continue;
            const Vec3<double> x_ij = ri.point.position - rj.point.position;
            const double r2 = norm2(x_ij);
            if (r2 >= support2 || r2 == 0.0) continue;
            const double r = std::sqrt(r2);
            const Vec3<double> grad_w = kernel.gradient_factor(r) * x_ij;
            // R_i + R_j = 0 when neither is in tension: W (for F^n) is then not needed.
            const double w = Form::artificial_stress && (ri.tensile || rj.tensile) ? kernel.value(r) : 0.0;
            MomentumPoint<double> point_i = ri.point, point_j = rj.point;
            Boundary::present(side_i, point_i, side_j, point_j);
            const MomentumPair<double> pair =
                momentum_pair<double, Form::artificial_stress>(point_i, point_j, rj.mass, w, grad_w, prm);
            const Vec3<double> extra = Boundary::extra_acceleration(side_i, side_j, x_ij, r, ri.mass, rj.mass, prm);
            sum.acceleration += pair.acceleration + extra;
            sum.repulsion += extra;
            sum.viscous += pair.viscous_acceleration;
            sum.artificial_stress += pair.artificial_stress_acceleration;
          }
          finish(i, sum, out);
        }
      });
    }
  });
  global_sum(totals.data(), totals.size());
  viscous_powers_ = {totals[0], totals[1]};
  artificial_stress_powers_ = {totals[2], totals[3]};
  core_.set_axial_force_parts(totals.data() + 4);
}

void CpuEngine::pass_boundary_stress() {
  const double eps_as = scene_.numerics.artificial_stress_epsilon;
  const Vec3<double> gravity = core_.boundary_parameters().gravity;
  std::vector<Vec3<double>> body_acceleration(core_.bodies().size());
  for (std::size_t b = 0; b < body_acceleration.size(); ++b) body_acceleration[b] = core_.body_acceleration(b);
  with_run_formulation(scene_, options_.specialise_terms, h_, [&](auto form) {
    using Form = decltype(form);
    using Boundary = typename Form::Boundary;
    if constexpr (extrapolates_stress<Boundary>()) {
      const auto& kernel = form.kernel;
      const double support2 = kernel.support_radius() * kernel.support_radius();
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < owned_; ++i) {
        if (Boundary::stress_source(PairSide{p_.kind[i], p_.body_id[i]}) != BoundaryStress::extrapolated) continue;
        const Vec3<double> xw{p_.x[i], p_.y[i], p_.z[i]};
        ExtrapolationSums<double> sums;
        for (const std::uint32_t* it = neighbours_.begin(i); it != neighbours_.end(i); ++it) {
          const std::uint32_t j = *it;
          if (!is_kind(p_.kind[j], ParticleKind::soil)) continue;
          const Vec3<double> soil_minus_wall = Vec3<double>{p_.x[j], p_.y[j], p_.z[j]} - xw;
          const double r2 = norm2(soil_minus_wall);
          if (r2 >= support2) continue;
          accumulate_extrapolation(sums, Sym3<double>{p_.sxx[j], p_.syy[j], p_.szz[j], p_.sxy[j], p_.syz[j], p_.sxz[j]},
                                   p_.density[j], soil_minus_wall, kernel.value(std::sqrt(r2)));
        }
        const Vec3<double> a_w = is_kind(p_.kind[i], ParticleKind::body)
                                     ? body_acceleration[static_cast<std::size_t>(p_.body_id[i])]
                                     : Vec3<double>{};
        const Sym3<double> s = extrapolated_stress(sums, gravity - a_w);
        p_.sxx[i] = s.xx; p_.syy[i] = s.yy; p_.szz[i] = s.zz; p_.sxy[i] = s.xy; p_.syz[i] = s.yz; p_.sxz[i] = s.xz;
        const Sym3<double> r = Form::artificial_stress ? artificial_stress(s, p_.density[i], eps_as) : Sym3<double>{};
        rxx_[i] = r.xx; ryy_[i] = r.yy; rzz_[i] = r.zz; rxy_[i] = r.xy; ryz_[i] = r.yz; rxz_[i] = r.xz;
      }
    }
  });
}


}  // namespace sph::reference
