#pragma once
// CUDA kernels of the GPU engine: one thread (or, for pass B, optionally one warp) per
// particle, gathering over the cells around the particle's cell as contiguous x-rows of the
// sorted order. The physics is the shared pointwise code of sph/physics/, reached through
// the run's Formulation (formulation.hpp): Form::kernel, Form::Model, Form::Boundary.
#include <cstdint>
#include <cstring>

#include "device_views.cuh"
#include "sph/particles/particle_kind.hpp"
#include "sph/physics/artificial_terms.hpp"
#include "sph/physics/compensated_sum.hpp"
#include "sph/physics/formulation.hpp"
#include "sph/physics/pair_terms.hpp"
#include "sph/physics/state_checks.hpp"

namespace sph::solver {

constexpr std::uint8_t kSoil = static_cast<std::uint8_t>(ParticleKind::soil);
constexpr std::uint8_t kWall = static_cast<std::uint8_t>(ParticleKind::wall);
constexpr std::uint8_t kBody = static_cast<std::uint8_t>(ParticleKind::body);

__device__ inline void atomic_max_nonneg_float(unsigned int* address, float value) {
  atomicMax(address, __float_as_uint(value));
}

/// Sums v over the block's threads and adds the total to *target (one atomic per block).
template <int kBlock>
__device__ inline void block_add(double v, double* target) {
  for (int o = 16; o > 0; o >>= 1) v += __shfl_down_sync(0xffffffffu, v, o);
  __shared__ double warp_sums[kBlock / 32];
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  __syncthreads();
  if (lane == 0) warp_sums[warp] = v;
  __syncthreads();
  if (warp == 0) {
    v = lane < kBlock / 32 ? warp_sums[lane] : 0.0;
    for (int o = 16; o > 0; o >>= 1) v += __shfl_down_sync(0xffffffffu, v, o);
    if (lane == 0 && v != 0.0) atomicAdd(target, v);
  }
}

/// Calls f(begin, end) for the (2 reach + 1)^2 contiguous index ranges (x-rows of 2 reach + 1
/// cells) of the cells around particle i's cell.
template <class F>
__device__ inline void for_each_candidate_row(const CellView& cells, std::uint32_t i, F&& f) {
  const std::uint32_t key = cells.cell_key[i] >> cells.octant_bits;
  const int cx = static_cast<int>(key % static_cast<std::uint32_t>(cells.dims[0]));
  const int cy = static_cast<int>((key / static_cast<std::uint32_t>(cells.dims[0])) % static_cast<std::uint32_t>(cells.dims[1]));
  const int cz = static_cast<int>(key / static_cast<std::uint32_t>(cells.dims[0] * cells.dims[1]));
  const int r = cells.reach;
  const int x0 = max(cx - r, 0), x1 = min(cx + r, cells.dims[0] - 1);
  for (int z = max(cz - r, 0); z <= min(cz + r, cells.dims[2] - 1); ++z)
    for (int y = max(cy - r, 0); y <= min(cy + r, cells.dims[1] - 1); ++y) {
      const std::uint32_t row = static_cast<std::uint32_t>((z * cells.dims[1] + y) * cells.dims[0]);
      f(cells.cell_begin[row + x0], cells.cell_begin[row + x1 + 1]);
    }
}

/// Calls f(j) for every candidate particle j of particle i (for_each_candidate_row).
template <class F>
__device__ inline void for_each_candidate(const CellView& cells, std::uint32_t i, F&& f) {
  for_each_candidate_row(cells, i, [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t j = begin; j < end; ++j) f(j);
  });
}

// ---------------------------------------------------------------------------------------
// Integration kernels (see gpu_engine.cu for the step sequence).

/// Body particles follow their body's pose (Eq. 29); `set_position` false updates only v.
template <class Real>
__device__ inline void place_body_particle(ParticleView<Real> p, std::uint32_t i, const BodyPose<Real>* poses,
                                           const Real* body_offsets, std::uint32_t first_body_id, bool set_position,
                                           Real density) {
  const std::int32_t b = tag_body(p.tag[i]);
  const BodyPose<Real> pose = poses[b];
  const std::uint32_t slot = static_cast<std::uint32_t>(p.id[i]) - first_body_id;
  const Vec3<Real> r = rotate(pose.orientation, Vec3<Real>{body_offsets[3 * slot], body_offsets[3 * slot + 1],
                                                          body_offsets[3 * slot + 2]});
  if (set_position) {
    const Real m = p.position_mass[i].w;
    p.position_mass[i] = {pose.position.x + r.x, pose.position.y + r.y, pose.position.z + r.z, m};
    // The pose is exact to Real rounding; a body particle keeps no low words.
    Real4<Real> low = p.position_low_density_next[i];
    low.x = low.y = low.z = Real(0);
    p.position_low_density_next[i] = low;
  }
  const Vec3<Real> v = pose.velocity + cross(pose.angular_velocity, r);
  p.velocity_density[i] = {v.x, v.y, v.z, density};
}

/// Soil: v += kick_dt a (with settling damping), then x += drift_dt v (compensated). Bodies:
/// from poses. With fold_density, rho <- the density of pass A for every particle.
template <class Real, int kBlock>
__global__ void __launch_bounds__(kBlock) kick_drift_kernel(ParticleView<Real> p, Real kick_dt, Real drift_dt,
                                                            Real damping, bool fold_density, const BodyPose<Real>* poses,
                                                            const Real* body_offsets, std::uint32_t first_body_id,
                                                            StepScalars* scalars) {
  const std::uint32_t i = blockIdx.x * kBlock + threadIdx.x;
  double removed = 0;
  const std::uint32_t tag = i < p.n ? p.tag[i] : kGhostTagBit;
  if (!tag_is_ghost(tag)) {
    const std::uint8_t kind = tag_kind(tag);
    Real4<Real> vr = p.velocity_density[i];
    if (fold_density) vr.w = p.position_low_density_next[i].w;
    if (kind == kSoil) {
      const Real4<Real> a = p.acceleration_strain[i];
      Real vx = vr.x + kick_dt * a.x, vy = vr.y + kick_dt * a.y, vz = vr.z + kick_dt * a.z;
      if (damping < Real(1)) {
        const double e0 = static_cast<double>(vx * vx + vy * vy + vz * vz);
        vx *= damping; vy *= damping; vz *= damping;
        removed = 0.5 * static_cast<double>(p.position_mass[i].w) * (1.0 - static_cast<double>(damping * damping)) * e0;
      }
      p.velocity_density[i] = {vx, vy, vz, vr.w};
      if (drift_dt != Real(0)) {
        Real4<Real> x = p.position_mass[i];
        Real4<Real> low = p.position_low_density_next[i];
        compensated_add(x.x, low.x, drift_dt * vx);
        compensated_add(x.y, low.y, drift_dt * vy);
        compensated_add(x.z, low.z, drift_dt * vz);
        p.position_mass[i] = x;
        p.position_low_density_next[i] = low;
      }
    } else if (kind == kBody) {
      place_body_particle(p, i, poses, body_offsets, first_body_id, drift_dt != Real(0), vr.w);
    } else if (fold_density) {
      p.velocity_density[i] = vr;
    }
  }
  block_add<kBlock>(removed, &scalars->damping_removed);
}

// ---------------------------------------------------------------------------------------
// Pass A: velocity gradient (Eqs. 23-24) and density rate (15) at mid-step, then the
// Drucker-Prager update, the artificial stress R and the new density.

/// Sums of pass A for one particle.
template <class Real>
struct StrainRateSums {
  Mat3<Real> velocity_gradient;
  Real density_rate = 0;
};

/// The PairSide (kind, body) of particle k, for the boundary treatment.
template <class Real>
__device__ inline PairSide side_of(const ParticleView<Real>& p, std::uint32_t k) {
  const std::uint32_t tag = p.tag[k];
  return PairSide{tag_kind(tag), tag_body(tag)};
}

/// Adds neighbour j to particle i's sums if j is inside i's support and the boundary treatment
/// lets it in.
template <class Real, class Form>
__device__ inline void add_strain_rate_pair(const ParticleView<Real>& p, std::uint32_t i, const Real4<Real>& xi,
                                            const Real4<Real>& vi, std::uint32_t j, const Form& form,
                                            Real support2, StrainRateSums<Real>& sums) {
  const Real4<Real> xj = p.position_mass[j];
  const Vec3<Real> x_ij{xi.x - xj.x, xi.y - xj.y, xi.z - xj.z};
  const Real r2 = norm2(x_ij);
  if (r2 >= support2 || j == i || r2 == Real(0)) return;
  if (!Form::Boundary::in_strain_rate(side_of(p, i), [&] { return side_of(p, j); })) return;
  const Real4<Real> vj = p.velocity_density[j];
  const Vec3<Real> grad_w = form.kernel.gradient_factor(math::sqrt(r2)) * x_ij;
  accumulate_velocity_gradient(sums.velocity_gradient, sums.density_rate, xj.w, vj.w,
                               Vec3<Real>{vi.x - vj.x, vi.y - vj.y, vi.z - vj.z}, grad_w);
}

/// True if j lies inside i's support (and is not i): the candidate test of pass A.
template <class Real>
__device__ inline bool inside_support(const ParticleView<Real>& p, std::uint32_t i, const Real4<Real>& xi,
                                      std::uint32_t j, Real support2) {
  const Real4<Real> xj = p.position_mass[j];
  const Real dx = xi.x - xj.x, dy = xi.y - xj.y, dz = xi.z - xj.z;
  const Real r2 = dx * dx + dy * dy + dz * dz;
  return r2 < support2 && j != i && r2 != Real(0);
}

/// New density, Drucker-Prager update and R of particle i from its sums; returns its plastic
/// work (J). (The watchdog tests the new stress and density in pass B, which loads them anyway:
/// here, at its register limit, any test costs this pass occupancy.)
template <class Form, class Real>
__device__ inline double finish_strain_rate(const ParticleView<Real>& p, std::uint32_t i, const StrainRateSums<Real>& sums,
                                            const typename Form::Model::template Parameters<Real>& material, Real dt,
                                            Real artificial_stress_epsilon, const BoundaryParameters<Real>& boundary) {
  const Real mass = p.position_mass[i].w;
  const Real rho = p.velocity_density[i].w;
  Real rho_new = rho + dt * sums.density_rate;
  const StressUpdate<Real> u = particle_stress_update<typename Form::Boundary, typename Form::Model>(
      side_of(p, i), stress_of<Real>(p.stress_a[i], p.stress_b[i]), sums.velocity_gradient, dt, material, boundary,
      rho_new);
  p.position_low_density_next[i].w = rho_new;
  const Sym3<Real>& stress = u.stress;
  if (u.plastic_strain_increment != Real(0)) p.acceleration_strain[i].w += u.plastic_strain_increment;
  const double plastic_work = static_cast<double>(mass / rho) * static_cast<double>(u.plastic_work_density);
  p.stress_a[i] = {stress.xx, stress.yy, stress.zz, stress.xy};
  if constexpr (Form::artificial_stress) {
    const Sym3<Real> r = artificial_stress(stress, rho_new, artificial_stress_epsilon);
    p.stress_b[i] = {stress.yz, stress.xz, r.xx, r.yy};
    p.stress_c[i] = {r.zz, r.xy, r.yz, r.xz};
  } else {
    (void)artificial_stress_epsilon;
    p.stress_b[i] = {stress.yz, stress.xz, Real(0), Real(0)};  // R stays 0 (stress_c: 0 from the start)
  }
  return plastic_work;
}

/// Pass A, one thread per particle.
template <class Real, class Form, int kBlock>
__global__ void __launch_bounds__(kBlock) velocity_gradient_kernel(ParticleView<Real> p, CellView cells, Form form,
                                                                   typename Form::Model::template Parameters<Real> material,
                                                                   Real dt, Real artificial_stress_epsilon,
                                                                   BoundaryParameters<Real> boundary, StepScalars* scalars) {
  const std::uint32_t i = blockIdx.x * kBlock + threadIdx.x;
  double plastic_work = 0;
  if (i < p.n && !tag_is_ghost(p.tag[i])) {
    const Real4<Real> xi = p.position_mass[i];
    const Real4<Real> vi = p.velocity_density[i];
    const Real support2 = form.kernel.support_radius() * form.kernel.support_radius();
    StrainRateSums<Real> sums;
    for_each_candidate(cells, i, [&](std::uint32_t j) { add_strain_rate_pair(p, i, xi, vi, j, form, support2, sums); });
    plastic_work = finish_strain_rate<Form>(p, i, sums, material, dt, artificial_stress_epsilon, boundary);
  }
  block_add<kBlock>(plastic_work, &scalars->plastic_work);
}

/// Runs `pair(j)` for every j of particle i's candidates with `acts(j)` true, 32 at a time on
/// the warp's lanes: the lanes test 32 candidates at once, the hits are queued in shared
/// memory (`queue`, 64 entries) and evaluated when 32 are waiting, so no lane idles while
/// another evaluates a pair. Every lane of the warp must call it with the same i.
template <class Acts, class Pair>
__device__ inline void for_each_neighbour_on_warp(const CellView& cells, std::uint32_t i, std::uint32_t* queue,
                                                  Acts&& acts, Pair&& pair) {
  const unsigned all = 0xffffffffu;
  const unsigned lane = threadIdx.x & 31u;
  int queued = 0;
  for_each_candidate_row(cells, i, [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t base = begin; base < end; base += 32) {
      const std::uint32_t j = base + lane;
      const bool hit = j < end && acts(j);
      const unsigned mask = __ballot_sync(all, hit);
      if (hit) queue[queued + __popc(mask & ((1u << lane) - 1u))] = j;
      queued += __popc(mask);
      __syncwarp();
      if (queued >= 32) {
        pair(queue[lane]);
        __syncwarp();
        if (static_cast<int>(lane) < queued - 32) queue[lane] = queue[32 + lane];
        __syncwarp();
        queued -= 32;
      }
    }
  });
  if (static_cast<int>(lane) < queued) pair(queue[lane]);
  __syncwarp();
}

/// Warp sum of a value, the total on every lane.
template <class Real>
__device__ inline Real warp_sum(Real v) {
  for (int o = 16; o > 0; o >>= 1) v += __shfl_xor_sync(0xffffffffu, v, o);
  return v;
}

/// Pass A, one warp per particle for the neighbour sums (for_each_neighbour_on_warp), then one
/// particle per lane for the Drucker-Prager update (GpuEngineOptions::strain_rate_loop).
template <class Real, class Form, int kBlock>
__global__ void __launch_bounds__(kBlock) velocity_gradient_kernel_warp(ParticleView<Real> p, CellView cells, Form form,
                                                                        typename Form::Model::template Parameters<Real> material,
                                                                        Real dt, Real artificial_stress_epsilon,
                                                                        BoundaryParameters<Real> boundary,
                                                                        StepScalars* scalars) {
  const unsigned lane = threadIdx.x & 31u;
  const std::uint32_t warp_first = blockIdx.x * kBlock + (threadIdx.x & ~31u);
  __shared__ std::uint32_t queues[kBlock / 32][64];
  std::uint32_t* queue = queues[threadIdx.x >> 5];
  const Real support2 = form.kernel.support_radius() * form.kernel.support_radius();
  StrainRateSums<Real> mine;  // lane k: the sums of particle warp_first + k
  for (unsigned k = 0; k < 32; ++k) {
    const std::uint32_t i = warp_first + k;
    if (i >= p.n) break;  // uniform over the warp
    if (tag_is_ghost(p.tag[i])) continue;  // uniform: its owner updates it
    const Real4<Real> xi = p.position_mass[i];
    const Real4<Real> vi = p.velocity_density[i];
    StrainRateSums<Real> part;
    for_each_neighbour_on_warp(
        cells, i, queue, [&](std::uint32_t j) { return inside_support(p, i, xi, j, support2); },
        [&](std::uint32_t j) { add_strain_rate_pair(p, i, xi, vi, j, form, support2, part); });
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) part.velocity_gradient.m[r][c] = warp_sum(part.velocity_gradient.m[r][c]);
    part.density_rate = warp_sum(part.density_rate);
    if (lane == k) mine = part;
  }
  const std::uint32_t i = warp_first + lane;
  double plastic_work = 0;
  if (i < p.n && !tag_is_ghost(p.tag[i]))
    plastic_work = finish_strain_rate<Form>(p, i, mine, material, dt, artificial_stress_epsilon, boundary);
  block_add<kBlock>(plastic_work, &scalars->plastic_work);
}

// ---------------------------------------------------------------------------------------
// Between passes A and B, for a treatment whose boundary stress is extrapolated from the soil
// (boundary/adami.hpp): one thread per owned wall or body particle sums its soil neighbours
// (their stress after pass A), then writes sigma_w and R from it.

template <class Real, class Form, int kBlock>
__global__ void __launch_bounds__(kBlock) boundary_stress_kernel(ParticleView<Real> p, CellView cells, Form form,
                                                                 Real artificial_stress_epsilon, Vec3<Real> gravity,
                                                                 const BodyPose<Real>* poses) {
  const std::uint32_t i = blockIdx.x * kBlock + threadIdx.x;
  if (i >= p.n) return;
  const std::uint32_t tag = p.tag[i];
  if (tag_is_ghost(tag) || tag_kind(tag) == kSoil) return;
  const Real4<Real> xw = p.position_mass[i];
  const Real support2 = form.kernel.support_radius() * form.kernel.support_radius();
  ExtrapolationSums<Real> sums;
  for_each_candidate(cells, i, [&](std::uint32_t j) {
    if (tag_kind(p.tag[j]) != kSoil) return;
    const Real4<Real> xs = p.position_mass[j];
    const Vec3<Real> soil_minus_wall{xs.x - xw.x, xs.y - xw.y, xs.z - xw.z};
    const Real r2 = norm2(soil_minus_wall);
    if (r2 >= support2) return;
    accumulate_extrapolation(sums, stress_of<Real>(p.stress_a[j], p.stress_b[j]), p.velocity_density[j].w,
                             soil_minus_wall, form.kernel.value(math::sqrt(r2)));
  });
  const Vec3<Real> a_w = tag_kind(tag) == kBody ? poses[tag_body(tag)].acceleration : Vec3<Real>{};
  const Sym3<Real> stress = extrapolated_stress(sums, gravity - a_w);
  p.stress_a[i] = {stress.xx, stress.yy, stress.zz, stress.xy};
  if constexpr (Form::artificial_stress) {
    const Sym3<Real> r = artificial_stress(stress, p.velocity_density[i].w, artificial_stress_epsilon);
    p.stress_b[i] = {stress.yz, stress.xz, r.xx, r.yy};
    p.stress_c[i] = {r.zz, r.xy, r.yz, r.xz};
  } else {
    (void)artificial_stress_epsilon;
    p.stress_b[i] = {stress.yz, stress.xz, Real(0), Real(0)};
  }
}

// ---------------------------------------------------------------------------------------
// Pass B: momentum (Eq. 16) -> a^{n+1}; body force and torque (Eqs. 27-28, 30-31); maxima
// of |a| and of the soil speed after the coming kick, for the next time step.

/// Without the artificial stress (Form::artificial_stress false) R is neither loaded nor tested.
template <class Form, class Real>
__device__ inline MomentumPoint<Real> load_point(const ParticleView<Real>& p, std::uint32_t k, const Real4<Real>& x,
                                                 Real sound_speed, bool& tensile) {
  const Real4<Real> v = p.velocity_density[k];
  const Real4<Real> a = p.stress_a[k], b = p.stress_b[k];
  MomentumPoint<Real> m;
  m.position = {x.x, x.y, x.z};
  m.velocity = {v.x, v.y, v.z};
  m.density = v.w;
  m.sound_speed = sound_speed;  // one c_s for every pair (SPEC 1; engine_core.hpp)
  m.stress = stress_of<Real>(a, b);
  if constexpr (Form::artificial_stress) {
    const Real4<Real> c = p.stress_c[k];
    m.artificial_stress = artificial_stress_of<Real>(b, c);
    tensile = b.z != Real(0) || b.w != Real(0) || c.x != Real(0) || c.y != Real(0) || c.z != Real(0) || c.w != Real(0);
  } else {
    tensile = false;
  }
  return m;
}

/// Particle i as pass B sees it.
template <class Real>
struct MomentumTarget {
  std::uint32_t index;
  std::uint8_t kind;
  std::int32_t body;
  Real4<Real> position_mass;
  MomentumPoint<Real> point;
  bool tensile;
};

template <class Form, class Real>
__device__ inline MomentumTarget<Real> load_target(const ParticleView<Real>& p, std::uint32_t i, Real sound_speed) {
  MomentumTarget<Real> t;
  t.index = i;
  const std::uint32_t tag = p.tag[i];
  t.kind = tag_kind(tag);
  t.body = tag_body(tag);
  t.position_mass = p.position_mass[i];
  t.point = load_point<Form>(p, i, t.position_mass, sound_speed, t.tensile);
  return t;
}

/// Sums of pass B for one particle.
template <class Real>
struct MomentumSums {
  Vec3<Real> acceleration{};
  Vec3<Real> viscous{}, artificial_stress{};  ///< the two terms' parts of it (pair_term_work.hpp)
  Real repulsion_z = Real(0);                 ///< the repulsive layer's part of acceleration.z
};

/// True if j acts on target i in the momentum equation: inside the support, not i itself, and
/// let in by the boundary treatment.
template <class Form, class Real>
__device__ inline bool acts_on(const ParticleView<Real>& p, const MomentumTarget<Real>& t, std::uint32_t j, Real support2) {
  const Real4<Real> xj = p.position_mass[j];
  const Real dx = t.position_mass.x - xj.x, dy = t.position_mass.y - xj.y, dz = t.position_mass.z - xj.z;
  const Real r2 = dx * dx + dy * dy + dz * dz;
  if (r2 >= support2 || j == t.index || r2 == Real(0)) return false;
  return Form::Boundary::in_momentum(PairSide{t.kind, t.body}, [&] { return side_of(p, j); });
}

/// Adds neighbour j's pair term (Eq. 16) to the sums of target i.
template <class Real, class Form>
__device__ inline void add_momentum_pair(const ParticleView<Real>& p, const MomentumTarget<Real>& t, std::uint32_t j,
                                         const Form& form, const MomentumParameters<Real>& prm, Real sound_speed,
                                         MomentumSums<Real>& sums) {
  using Boundary = typename Form::Boundary;
  const Real4<Real> xj = p.position_mass[j];
  const Vec3<Real> x_ij{t.position_mass.x - xj.x, t.position_mass.y - xj.y, t.position_mass.z - xj.z};
  const Real r = math::sqrt(norm2(x_ij));
  bool tensile_j = false;
  MomentumPoint<Real> pj = load_point<Form>(p, j, xj, sound_speed, tensile_j);
  const Vec3<Real> grad_w = form.kernel.gradient_factor(r) * x_ij;
  // R_i + R_j = 0 when neither is in tension: W (for F^n) is then not needed.
  const Real w = Form::artificial_stress && (t.tensile || tensile_j) ? form.kernel.value(r) : Real(0);
  const PairSide side_i{t.kind, t.body};
  const PairSide side_j = side_of(p, j);  // a load the compiler drops where the treatment ignores it
  MomentumPoint<Real> point_i = t.point;
  Boundary::present(side_i, point_i, side_j, pj);
  const MomentumPair<Real> pair = momentum_pair<Real, Form::artificial_stress>(point_i, pj, xj.w, w, grad_w, prm);
  const Vec3<Real> extra = Boundary::extra_acceleration(side_i, side_j, x_ij, r, t.position_mass.w, xj.w, prm);
  sums.acceleration += pair.acceleration + extra;
  sums.repulsion_z += extra.z;
  sums.viscous += pair.viscous_acceleration;
  sums.artificial_stress += pair.artificial_stress_acceleration;
}

/// What a particle's pass B contributes to the step's reductions: P and Q of the two pair
/// terms (pair_term_work.hpp), m a, and m a_z's viscosity, artificial-stress and repulsion parts
/// (a body's axial force split, AxialForceParts in sph/run/engine.hpp).
struct MomentumShares {
  double viscous = 0, viscous_q = 0, artificial_stress = 0, artificial_stress_q = 0, fx = 0, fy = 0, fz = 0;
  double fz_viscous = 0, fz_artificial_stress = 0, fz_repulsion = 0;
};

/// The watchdog's test of a target's stress and density (pass A's new values, loaded anyway).
template <class Real>
__device__ inline void check_target(const MomentumTarget<Real>& t, StepScalars* scalars) {
  if (!(stress_is_finite(t.point.stress) && density_is_sane(t.point.density))) atomicAdd(&scalars->unstable_count, 1u);
}

/// Stores a^{n+1} of particle i from its sums and returns its shares; also the maxima of the
/// soil's |a| and of |v| after the coming kick, and the watchdog's test of that velocity (finite,
/// at most the runaway bound: |v|^2 <= max_speed2) and of the position (finite).
template <class Real>
__device__ inline MomentumShares finish_momentum(const ParticleView<Real>& p, const MomentumTarget<Real>& t,
                                                 MomentumSums<Real> sums, Real gravity, Real half_dt, Real max_speed2,
                                                 StepScalars* scalars) {
  if (t.kind == kSoil) sums.acceleration.z -= gravity;
  const Vec3<Real> acc = sums.acceleration;
  const Real eps_p = p.acceleration_strain[t.index].w;
  p.acceleration_strain[t.index] = {acc.x, acc.y, acc.z, eps_p};
  MomentumShares s;
  const double m = static_cast<double>(t.position_mass.w);
  s.viscous = m * static_cast<double>(dot(t.point.velocity, sums.viscous));
  s.artificial_stress = m * static_cast<double>(dot(t.point.velocity, sums.artificial_stress));
  if (t.kind == kSoil) {
    s.viscous_q = m * static_cast<double>(dot(acc, sums.viscous));
    s.artificial_stress_q = m * static_cast<double>(dot(acc, sums.artificial_stress));
  }
  s.fx = m * static_cast<double>(acc.x);
  s.fy = m * static_cast<double>(acc.y);
  s.fz = m * static_cast<double>(acc.z);
  if (t.kind == kBody) {
    s.fz_viscous = m * static_cast<double>(sums.viscous.z);
    s.fz_artificial_stress = m * static_cast<double>(sums.artificial_stress.z);
    s.fz_repulsion = m * static_cast<double>(sums.repulsion_z);
  }
  if (t.kind == kSoil) {
    const Vec3<Real> v = t.point.velocity + half_dt * acc;
    atomic_max_nonneg_float(&scalars->max_speed2_bits, static_cast<float>(norm2(v)));
    atomic_max_nonneg_float(&scalars->max_accel2_bits, static_cast<float>(norm2(acc)));
    if (!(speed_is_sane(v.x, v.y, v.z, max_speed2) &&
          finite3(t.position_mass.x, t.position_mass.y, t.position_mass.z)))
      atomicAdd(&scalars->unstable_count, 1u);
  }
  check_target(t, scalars);
  return s;
}

/// a = 0 for a particle pass B skips; the accumulated plastic strain (same 4-vector) stays.
template <class Real>
__device__ inline void clear_acceleration(const ParticleView<Real>& p, std::uint32_t i) {
  const Real eps_p = p.acceleration_strain[i].w;
  p.acceleration_strain[i] = {Real(0), Real(0), Real(0), eps_p};
}

/// Block and warp reductions of the shares: powers, the walls' force, each body's force and
/// torque about its centre of mass. Every thread of the block must call it.
template <class Real, int kBlock>
__device__ inline void reduce_momentum_shares(const MomentumShares& s, bool valid, std::uint8_t kind, std::int32_t body,
                                              const Real4<Real>& position, bool walls, const BodyPose<Real>* poses,
                                              int body_count, StepScalars* scalars) {
  block_add<kBlock>(s.viscous, &scalars->viscous_power);
  block_add<kBlock>(s.viscous_q, &scalars->viscous_along_acceleration);
  block_add<kBlock>(s.artificial_stress, &scalars->artificial_stress_power);
  block_add<kBlock>(s.artificial_stress_q, &scalars->artificial_stress_along_acceleration);
  const unsigned lanes = 0xffffffffu;
  const bool is_wall = valid && kind == kWall && walls;
  if (__any_sync(lanes, is_wall)) {
    double w[3] = {is_wall ? s.fx : 0.0, is_wall ? s.fy : 0.0, is_wall ? s.fz : 0.0};
    for (int c = 0; c < 3; ++c) {
      for (int o = 16; o > 0; o >>= 1) w[c] += __shfl_down_sync(lanes, w[c], o);
      if ((threadIdx.x & 31) == 0) atomicAdd(&scalars->wall_force[c], w[c]);
    }
  }
  const bool is_body = valid && kind == kBody;
  if (__any_sync(lanes, is_body)) {
    for (int b = 0; b < body_count; ++b) {
      const bool mine = is_body && body == b;
      if (!__any_sync(lanes, mine)) continue;
      double t[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
      if (mine) {
        const Vec3<double> r{static_cast<double>(position.x - poses[b].position.x),
                             static_cast<double>(position.y - poses[b].position.y),
                             static_cast<double>(position.z - poses[b].position.z)};
        const Vec3<double> f{s.fx, s.fy, s.fz};
        const Vec3<double> q = cross(r, f);
        t[0] = s.fx; t[1] = s.fy; t[2] = s.fz; t[3] = q.x; t[4] = q.y; t[5] = q.z;
        t[6] = s.fz_viscous; t[7] = s.fz_artificial_stress; t[8] = s.fz_repulsion;
      }
      for (int c = 0; c < 9; ++c) {
        for (int o = 16; o > 0; o >>= 1) t[c] += __shfl_down_sync(lanes, t[c], o);
        if ((threadIdx.x & 31) == 0)
          atomicAdd(c < 6 ? &scalars->body[b][c] : &scalars->body_axial_parts[b][c - 6], t[c]);
      }
    }
  }
}

/// Pass B, one thread per particle.
template <class Real, class Form, int kBlock>
__global__ void __launch_bounds__(kBlock) momentum_kernel(ParticleView<Real> p, CellView cells, Form form,
                                                          MomentumParameters<Real> prm, Real sound_speed,
                                                          Real gravity, Real half_dt, Real max_speed2, bool walls,
                                                          const BodyPose<Real>* poses, int body_count,
                                                          StepScalars* scalars) {
  const std::uint32_t i = blockIdx.x * kBlock + threadIdx.x;
  MomentumShares shares;
  MomentumTarget<Real> t{};
  t.kind = kWall;
  const bool valid = i < p.n && !tag_is_ghost(p.tag[i]);  // a ghost's owner computes its a
  if (valid) {
    t = load_target<Form>(p, i, sound_speed);
    if (t.kind != kWall || walls) {
      const Real support2 = form.kernel.support_radius() * form.kernel.support_radius();
      MomentumSums<Real> sums;
      for_each_candidate(cells, i, [&](std::uint32_t j) {
        if (acts_on<Form>(p, t, j, support2)) add_momentum_pair(p, t, j, form, prm, sound_speed, sums);
      });
      shares = finish_momentum(p, t, sums, gravity, half_dt, max_speed2, scalars);
    } else {
      clear_acceleration(p, i);  // a wall, when wall reactions are not tracked
      check_target(t, scalars);
    }
  }
  reduce_momentum_shares<Real, kBlock>(shares, valid, t.kind, t.body, t.position_mass, walls, poses, body_count,
                                       scalars);
}

/// Pass B, one warp per particle for the pair terms (for_each_neighbour_on_warp), then one
/// particle per lane to finish (GpuEngineOptions::force_loop).
template <class Real, class Form, int kBlock>
__global__ void __launch_bounds__(kBlock) momentum_kernel_warp(ParticleView<Real> p, CellView cells, Form form,
                                                               MomentumParameters<Real> prm, Real sound_speed,
                                                               Real gravity, Real half_dt, Real max_speed2, bool walls,
                                                               const BodyPose<Real>* poses, int body_count,
                                                               StepScalars* scalars) {
  const unsigned lane = threadIdx.x & 31u;
  const std::uint32_t warp_first = blockIdx.x * kBlock + (threadIdx.x & ~31u);
  __shared__ std::uint32_t queues[kBlock / 32][64];
  std::uint32_t* queue = queues[threadIdx.x >> 5];
  const Real support2 = form.kernel.support_radius() * form.kernel.support_radius();
  MomentumSums<Real> mine;  // lane k: the sums of particle warp_first + k
  for (unsigned k = 0; k < 32; ++k) {
    const std::uint32_t i = warp_first + k;
    if (i >= p.n) break;  // uniform over the warp
    const MomentumTarget<Real> t = load_target<Form>(p, i, sound_speed);
    if ((t.kind == kWall && !walls) || tag_is_ghost(p.tag[i])) continue;
    MomentumSums<Real> part;
    for_each_neighbour_on_warp(
        cells, i, queue, [&](std::uint32_t j) { return acts_on<Form>(p, t, j, support2); },
        [&](std::uint32_t j) { add_momentum_pair(p, t, j, form, prm, sound_speed, part); });
    for (int c = 0; c < 3; ++c) {
      part.acceleration[c] = warp_sum(part.acceleration[c]);
      part.viscous[c] = warp_sum(part.viscous[c]);
      part.artificial_stress[c] = warp_sum(part.artificial_stress[c]);
    }
    part.repulsion_z = warp_sum(part.repulsion_z);
    if (lane == k) mine = part;
  }
  const std::uint32_t i = warp_first + lane;
  MomentumShares shares;
  MomentumTarget<Real> t{};
  t.kind = kWall;
  const bool valid = i < p.n && !tag_is_ghost(p.tag[i]);  // a ghost's owner computes its a
  if (valid) {
    t = load_target<Form>(p, i, sound_speed);
    if (t.kind != kWall || walls) {
      shares = finish_momentum(p, t, mine, gravity, half_dt, max_speed2, scalars);
    } else {
      clear_acceleration(p, i);  // a wall, when wall reactions are not tracked
      check_target(t, scalars);
    }
  }
  reduce_momentum_shares<Real, kBlock>(shares, valid, t.kind, t.body, t.position_mass, walls, poses, body_count,
                                       scalars);
}

// ---------------------------------------------------------------------------------------
// Sorting support.

/// Sort key of each particle's current position: its cell, times 8 plus its octant inside the
/// cell when octant_bits = 3 (the threads of a warp then sit closer together).
template <class Real>
__global__ void cell_key_kernel(const Real4<Real>* x, std::uint32_t n, Real ox, Real oy, Real oz, Real inv_cell,
                                int dx, int dy, int dz, int octant_bits, std::uint32_t* keys, std::uint32_t* values) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const Real4<Real> q = x[i];
  const Real fx = (q.x - ox) * inv_cell, fy = (q.y - oy) * inv_cell, fz = (q.z - oz) * inv_cell;
  const int cx = min(max(static_cast<int>(fx), 0), dx - 1);
  const int cy = min(max(static_cast<int>(fy), 0), dy - 1);
  const int cz = min(max(static_cast<int>(fz), 0), dz - 1);
  const std::uint32_t cell = static_cast<std::uint32_t>((cz * dy + cy) * dx + cx);
  const std::uint32_t octant = (fz - Real(cz) >= Real(0.5) ? 4u : 0u) | (fy - Real(cy) >= Real(0.5) ? 2u : 0u) |
                               (fx - Real(cx) >= Real(0.5) ? 1u : 0u);
  keys[i] = octant_bits == 0 ? cell : (cell << octant_bits) | octant;
  values[i] = i;
}

/// cell_begin[c] = first sorted index whose cell >= c, for c in [0, cells]. (A template so
/// that the header can be included by more than one translation unit.)
template <class Key>
__global__ void cell_begin_kernel(const Key* sorted_keys, std::uint32_t n, std::uint32_t cells,
                                  int octant_bits, std::uint32_t* cell_begin) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i > n) return;
  const Key lo = i == 0 ? 0 : (sorted_keys[i - 1] >> octant_bits) + 1;
  const Key hi = i == n ? cells : sorted_keys[i] >> octant_bits;
  for (Key c = lo; c <= hi && c <= cells; ++c) cell_begin[c] = i;
}

template <class T>
__global__ void gather_kernel(const T* in, const std::uint32_t* order, std::uint32_t n, T* out) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) out[i] = in[order[i]];
}

/// Bounding box of the positions as ordered-int atomics (sign-aware float ordering).
__device__ inline int float_to_ordered(float f) {
  const int i = __float_as_int(f);
  return i >= 0 ? i : i ^ 0x7FFFFFFF;
}
__host__ __device__ inline float ordered_to_float(int i) {
#ifdef __CUDA_ARCH__
  return __int_as_float(i >= 0 ? i : i ^ 0x7FFFFFFF);
#else
  const int b = i >= 0 ? i : i ^ 0x7FFFFFFF;
  float f;
  memcpy(&f, &b, sizeof f);
  return f;
#endif
}

template <class Real>
__global__ void bounding_box_kernel(const Real4<Real>* x, std::uint32_t n, int* box) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const Real4<Real> q = x[i];
  const float c[3] = {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z)};
  for (int a = 0; a < 3; ++a) {
    atomicMin(box + a, float_to_ordered(c[a]));
    atomicMax(box + 3 + a, float_to_ordered(c[a]));
  }
}

// ---------------------------------------------------------------------------------------
// Halo of a decomposed run (gpu_domain.hpp): the ghosts' neighbour fields travel as records of
// `fields` packed 4-vectors, record k = the 4-vectors of particle at[k], field after field.

template <class Real>
struct HaloFields {
  static constexpr int kMax = 5;
  Real4<Real>* field[kMax];
  int count;
};

template <class Real>
__global__ void pack_halo_kernel(HaloFields<Real> f, const std::uint32_t* at, std::uint32_t records, Real4<Real>* out) {
  const std::uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= records) return;
  const std::uint32_t i = at[k];
  for (int c = 0; c < f.count; ++c) out[static_cast<std::size_t>(k) * f.count + c] = f.field[c][i];
}

template <class Real>
__global__ void unpack_halo_kernel(HaloFields<Real> f, const std::uint32_t* at, std::uint32_t records,
                                   const Real4<Real>* in) {
  const std::uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= records) return;
  const std::uint32_t i = at[k];
  for (int c = 0; c < f.count; ++c) f.field[c][i] = in[static_cast<std::size_t>(k) * f.count + c];
}

/// where[order[p]] = p: the sorted position of each particle's pre-sort index.
__global__ inline void invert_order_kernel(const std::uint32_t* order, std::uint32_t n, std::uint32_t* where) {
  const std::uint32_t p = blockIdx.x * blockDim.x + threadIdx.x;
  if (p < n) where[order[p]] = p;
}

/// out[k] = where[index[k]].
__global__ inline void map_indices_kernel(const std::uint32_t* where, const std::uint32_t* index, std::uint32_t n,
                                          std::uint32_t* out) {
  const std::uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k < n) out[k] = where[index[k]];
}

// ---------------------------------------------------------------------------------------
// Diagnostics: energy and momentum sums in double.

template <class Real, class Form, int kBlock>
__global__ void __launch_bounds__(kBlock) energy_kernel(ParticleView<Real> p,
                                                        typename Form::Model::template Parameters<Real> material,
                                                        Real gravity, EnergySums* sums) {
  using Model = typename Form::Model;
  const std::uint32_t i = blockIdx.x * kBlock + threadIdx.x;
  double ke = 0, pe = 0, el = 0, px = 0, py = 0, pz = 0;
  if (i < p.n && !tag_is_ghost(p.tag[i])) {
    const Sym3<Real> s = stress_of<Real>(p.stress_a[i], p.stress_b[i]);
    const Real4<Real> x = p.position_mass[i], v = p.velocity_density[i];
    const double m = static_cast<double>(x.w);
    if (boundary_stores_elastic_energy<typename Form::Boundary>() || tag_kind(p.tag[i]) == kSoil)
      el = m / static_cast<double>(v.w) * static_cast<double>(Model::elastic_energy(s, material));
    if (tag_kind(p.tag[i]) == kSoil) {
      const double vx = v.x, vy = v.y, vz = v.z;
      const double v2 = vx * vx + vy * vy + vz * vz;
      if (!isfinite(v2) || !isfinite(static_cast<double>(s.zz))) atomicAdd(&sums->non_finite, 1);
      ke = 0.5 * m * v2;
      pe = m * static_cast<double>(gravity) * static_cast<double>(x.z);
      px = m * vx; py = m * vy; pz = m * vz;
      atomic_max_nonneg_float(&sums->max_speed2_bits, static_cast<float>(v2));
    }
  }
  block_add<kBlock>(ke, &sums->kinetic_soil);
  block_add<kBlock>(pe, &sums->gravitational_soil);
  block_add<kBlock>(el, &sums->elastic);
  block_add<kBlock>(px, &sums->momentum[0]);
  block_add<kBlock>(py, &sums->momentum[1]);
  block_add<kBlock>(pz, &sums->momentum[2]);
}

}  // namespace sph::solver
