#pragma once
// CUDA kernels of the GPU engine: one thread per particle, gather over the 27 cells around
// the particle's cell (as 9 contiguous x-rows of the sorted order). The physics is the shared
// pointwise code of sph/physics/.
#include <cstdint>
#include <cstring>

#include "device_views.cuh"
#include "sph/particles/particle_kind.hpp"
#include "sph/physics/artificial_terms.hpp"
#include "sph/physics/drucker_prager.hpp"
#include "sph/physics/kernels.hpp"
#include "sph/physics/pair_terms.hpp"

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

/// Calls f(j) for every particle j in the 27 cells around particle i's cell.
template <class F>
__device__ inline void for_each_candidate(const CellView& cells, std::uint32_t i, F&& f) {
  const std::uint32_t key = cells.cell_key[i];
  const int cx = static_cast<int>(key % static_cast<std::uint32_t>(cells.dims[0]));
  const int cy = static_cast<int>((key / static_cast<std::uint32_t>(cells.dims[0])) % static_cast<std::uint32_t>(cells.dims[1]));
  const int cz = static_cast<int>(key / static_cast<std::uint32_t>(cells.dims[0] * cells.dims[1]));
  const int x0 = max(cx - 1, 0), x1 = min(cx + 1, cells.dims[0] - 1);
  for (int z = max(cz - 1, 0); z <= min(cz + 1, cells.dims[2] - 1); ++z)
    for (int y = max(cy - 1, 0); y <= min(cy + 1, cells.dims[1] - 1); ++y) {
      const std::uint32_t row = static_cast<std::uint32_t>((z * cells.dims[1] + y) * cells.dims[0]);
      const std::uint32_t b = cells.cell_begin[row + x0], e = cells.cell_begin[row + x1 + 1];
      for (std::uint32_t j = b; j < e; ++j) f(j);
    }
}

// ---------------------------------------------------------------------------------------
// Integration kernels (see gpu_engine.cu for the step sequence).

/// Body particles follow their body's pose (Eq. 29); `set_position` false updates only v.
template <class Real>
__device__ inline void place_body_particle(ParticleView<Real> p, std::uint32_t i, const BodyPose<Real>* poses,
                                           const Real* body_offsets, std::uint32_t first_body_id, bool set_position) {
  const std::int32_t b = tag_body(p.tag[i]);
  const BodyPose<Real> pose = poses[b];
  const std::uint32_t slot = static_cast<std::uint32_t>(p.id[i]) - first_body_id;
  const Vec3<Real> r = rotate(pose.orientation, Vec3<Real>{body_offsets[3 * slot], body_offsets[3 * slot + 1],
                                                          body_offsets[3 * slot + 2]});
  if (set_position) {
    p.x[i] = pose.position.x + r.x;
    p.y[i] = pose.position.y + r.y;
    p.z[i] = pose.position.z + r.z;
    p.position_mass[i] = {p.x[i], p.y[i], p.z[i], p.mass[i]};
  }
  const Vec3<Real> v = pose.velocity + cross(pose.angular_velocity, r);
  p.vx[i] = v.x;
  p.vy[i] = v.y;
  p.vz[i] = v.z;
}

/// Soil: v += kick_dt a (with settling damping), then x += drift_dt v. Bodies: from poses.
template <class Real, int kBlock>
__global__ void __launch_bounds__(kBlock) kick_drift_kernel(ParticleView<Real> p, Real kick_dt, Real drift_dt,
                                                            Real damping, const BodyPose<Real>* poses,
                                                            const Real* body_offsets, std::uint32_t first_body_id,
                                                            StepScalars* scalars) {
  const std::uint32_t i = blockIdx.x * kBlock + threadIdx.x;
  double removed = 0;
  if (i < p.n) {
    const std::uint8_t kind = tag_kind(p.tag[i]);
    if (kind == kSoil) {
      Real vx = p.vx[i] + kick_dt * p.ax[i], vy = p.vy[i] + kick_dt * p.ay[i], vz = p.vz[i] + kick_dt * p.az[i];
      if (damping < Real(1)) {
        const double e0 = static_cast<double>(vx * vx + vy * vy + vz * vz);
        vx *= damping; vy *= damping; vz *= damping;
        removed = 0.5 * static_cast<double>(p.mass[i]) * (1.0 - static_cast<double>(damping * damping)) * e0;
      }
      p.vx[i] = vx; p.vy[i] = vy; p.vz[i] = vz;
      if (drift_dt != Real(0)) {
        p.x[i] += drift_dt * vx; p.y[i] += drift_dt * vy; p.z[i] += drift_dt * vz;
        p.position_mass[i] = {p.x[i], p.y[i], p.z[i], p.mass[i]};
      }
    } else if (kind == kBody) {
      place_body_particle(p, i, poses, body_offsets, first_body_id, drift_dt != Real(0));
    }
  }
  block_add<kBlock>(removed, &scalars->damping_removed);
}

// ---------------------------------------------------------------------------------------
// Pass A: velocity gradient (Eqs. 23-24) and density rate (15) at mid-step, then the
// Drucker-Prager update, the artificial stress R and the new density.

template <class Real, class Kernel, int kBlock>
__global__ void __launch_bounds__(kBlock) velocity_gradient_kernel(ParticleView<Real> p, CellView cells, Kernel kernel,
                                                                   DruckerPragerMaterial<Real> material, Real dt,
                                                                   Real artificial_stress_epsilon, StepScalars* scalars) {
  const std::uint32_t i = blockIdx.x * kBlock + threadIdx.x;
  double plastic_work = 0;
  if (i < p.n) {
    const Vec3<Real> xi{p.x[i], p.y[i], p.z[i]};
    const Vec3<Real> vi{p.vx[i], p.vy[i], p.vz[i]};
    const Real support2 = kernel.support_radius() * kernel.support_radius();
    Mat3<Real> velocity_gradient;
    Real density_rate = 0;
    for_each_candidate(cells, i, [&](std::uint32_t j) {
      const Real4<Real> pj = p.position_mass[j];
      const Vec3<Real> x_ij{xi.x - pj.x, xi.y - pj.y, xi.z - pj.z};
      const Real r2 = norm2(x_ij);
      if (r2 >= support2 || j == i || r2 == Real(0)) return;
      const Vec3<Real> grad_w = kernel.gradient_factor(math::sqrt(r2)) * x_ij;
      const Vec3<Real> v_ij{vi.x - __ldg(p.vx + j), vi.y - __ldg(p.vy + j), vi.z - __ldg(p.vz + j)};
      accumulate_velocity_gradient(velocity_gradient, density_rate, pj.w, __ldg(p.density + j), v_ij, grad_w);
    });
    const Real rho = p.density[i];
    const Real rho_new = rho + dt * density_rate;
    p.density_next[i] = rho_new;
    const Sym3<Real> stress{p.sxx[i], p.syy[i], p.szz[i], p.sxy[i], p.syz[i], p.sxz[i]};
    const StressUpdate<Real> u = drucker_prager_update(stress, velocity_gradient, dt, material);
    p.sxx[i] = u.stress.xx; p.syy[i] = u.stress.yy; p.szz[i] = u.stress.zz;
    p.sxy[i] = u.stress.xy; p.syz[i] = u.stress.yz; p.sxz[i] = u.stress.xz;
    p.plastic_strain[i] += u.plastic_strain_increment;
    plastic_work = static_cast<double>(p.mass[i] / rho) * static_cast<double>(u.plastic_work_density);
    const Sym3<Real> r = artificial_stress(u.stress, rho_new, artificial_stress_epsilon);
    p.rxx[i] = r.xx; p.ryy[i] = r.yy; p.rzz[i] = r.zz; p.rxy[i] = r.xy; p.ryz[i] = r.yz; p.rxz[i] = r.xz;
  }
  block_add<kBlock>(plastic_work, &scalars->plastic_work);
}

// ---------------------------------------------------------------------------------------
// Pass B: momentum (Eq. 16) -> a^{n+1}; body force and torque (Eqs. 27-28, 30-31); maxima
// of |a| and of the soil speed after the coming kick, for the next time step.

template <class Real>
__device__ inline MomentumPoint<Real> load_point(const ParticleView<Real>& p, std::uint32_t k, Real constrained_modulus) {
  MomentumPoint<Real> m;
  m.position = {__ldg(p.x + k), __ldg(p.y + k), __ldg(p.z + k)};
  m.velocity = {__ldg(p.vx + k), __ldg(p.vy + k), __ldg(p.vz + k)};
  m.density = __ldg(p.density + k);
  m.sound_speed = math::sqrt(constrained_modulus / m.density);
  m.stress = {__ldg(p.sxx + k), __ldg(p.syy + k), __ldg(p.szz + k), __ldg(p.sxy + k), __ldg(p.syz + k), __ldg(p.sxz + k)};
  m.artificial_stress = {__ldg(p.rxx + k), __ldg(p.ryy + k), __ldg(p.rzz + k),
                         __ldg(p.rxy + k), __ldg(p.ryz + k), __ldg(p.rxz + k)};
  return m;
}

template <class Real, class Kernel, int kBlock>
__global__ void __launch_bounds__(kBlock) momentum_kernel(ParticleView<Real> p, CellView cells, Kernel kernel,
                                                          MomentumParameters<Real> prm, Real constrained_modulus,
                                                          Real gravity, Real half_dt, bool walls,
                                                          const BodyPose<Real>* poses, int body_count,
                                                          StepScalars* scalars) {
  const std::uint32_t i = blockIdx.x * kBlock + threadIdx.x;
  double viscous = 0, as_power = 0;
  double fx = 0, fy = 0, fz = 0;
  std::uint8_t kind = kWall;
  std::int32_t body = -1;
  if (i < p.n) {
    const std::uint32_t tag = p.tag[i];
    kind = tag_kind(tag);
    body = tag_body(tag);
    if (kind != kWall || walls) {
      const MomentumPoint<Real> pi = load_point(p, i, constrained_modulus);
      const Real support2 = kernel.support_radius() * kernel.support_radius();
      Vec3<Real> acc{};
      Real v_sum = 0, as_sum = 0;
      for_each_candidate(cells, i, [&](std::uint32_t j) {
        const Real4<Real> pj = p.position_mass[j];
        const Vec3<Real> x_ij{pi.position.x - pj.x, pi.position.y - pj.y, pi.position.z - pj.z};
        const Real r2 = norm2(x_ij);
        if (r2 >= support2 || j == i || r2 == Real(0)) return;
        const std::uint32_t tag_j = __ldg(p.tag + j);
        const std::uint8_t kind_j = tag_kind(tag_j);
        // Internal forces of a rigid body cancel; wall-wall pairs move nothing.
        if (kind == kBody && kind_j == kBody && tag_body(tag_j) == body) return;
        if (kind == kWall && kind_j == kWall) return;
        const Real r = math::sqrt(r2);
        const Vec3<Real> grad_w = kernel.gradient_factor(r) * x_ij;
        const MomentumPair<Real> pair =
            momentum_pair(pi, load_point(p, j, constrained_modulus), pj.w, kernel.value(r), grad_w, prm);
        acc += pair.acceleration;
        v_sum += pair.viscous_power;
        as_sum += pair.artificial_stress_power;
      });
      if (kind == kSoil) acc.z -= gravity;
      p.ax[i] = acc.x; p.ay[i] = acc.y; p.az[i] = acc.z;
      const double m = static_cast<double>(p.mass[i]);
      viscous = m * static_cast<double>(v_sum);
      as_power = m * static_cast<double>(as_sum);
      fx = m * static_cast<double>(acc.x);
      fy = m * static_cast<double>(acc.y);
      fz = m * static_cast<double>(acc.z);
      if (kind == kSoil) {
        const Real vx = pi.velocity.x + half_dt * acc.x, vy = pi.velocity.y + half_dt * acc.y,
                   vz = pi.velocity.z + half_dt * acc.z;
        atomic_max_nonneg_float(&scalars->max_speed2_bits, static_cast<float>(vx * vx + vy * vy + vz * vz));
        atomic_max_nonneg_float(&scalars->max_accel2_bits, static_cast<float>(norm2(acc)));
      }
    } else {
      p.ax[i] = p.ay[i] = p.az[i] = Real(0);
    }
  }
  block_add<kBlock>(viscous, &scalars->viscous_power);
  block_add<kBlock>(as_power, &scalars->artificial_stress_power);
  // Walls' and bodies' shares: warp-reduce per body (bodies are few), one atomic per warp.
  const unsigned lanes = 0xffffffffu;
  const bool is_wall = kind == kWall && walls && i < p.n;
  if (__any_sync(lanes, is_wall)) {
    double w[3] = {is_wall ? fx : 0.0, is_wall ? fy : 0.0, is_wall ? fz : 0.0};
    for (int c = 0; c < 3; ++c) {
      for (int o = 16; o > 0; o >>= 1) w[c] += __shfl_down_sync(lanes, w[c], o);
      if ((threadIdx.x & 31) == 0) atomicAdd(&scalars->wall_force[c], w[c]);
    }
  }
  const bool is_body = kind == kBody && i < p.n;
  if (__any_sync(lanes, is_body)) {
    for (int b = 0; b < body_count; ++b) {
      const bool mine = is_body && body == b;
      if (!__any_sync(lanes, mine)) continue;
      double s[6] = {0, 0, 0, 0, 0, 0};
      if (mine) {
        const Vec3<double> r{static_cast<double>(p.x[i] - poses[b].position.x),
                             static_cast<double>(p.y[i] - poses[b].position.y),
                             static_cast<double>(p.z[i] - poses[b].position.z)};
        const Vec3<double> f{fx, fy, fz};
        const Vec3<double> t = cross(r, f);
        s[0] = fx; s[1] = fy; s[2] = fz; s[3] = t.x; s[4] = t.y; s[5] = t.z;
      }
      for (int c = 0; c < 6; ++c) {
        for (int o = 16; o > 0; o >>= 1) s[c] += __shfl_down_sync(lanes, s[c], o);
        if ((threadIdx.x & 31) == 0) atomicAdd(&scalars->body[b][c], s[c]);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// Sorting support.

/// Cell key of each particle's current position in the grid.
template <class Real>
__global__ void cell_key_kernel(const Real* x, const Real* y, const Real* z, std::uint32_t n, Real ox, Real oy, Real oz,
                                Real inv_cell, int dx, int dy, int dz, std::uint32_t* keys, std::uint32_t* values) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const int cx = min(max(static_cast<int>((x[i] - ox) * inv_cell), 0), dx - 1);
  const int cy = min(max(static_cast<int>((y[i] - oy) * inv_cell), 0), dy - 1);
  const int cz = min(max(static_cast<int>((z[i] - oz) * inv_cell), 0), dz - 1);
  keys[i] = static_cast<std::uint32_t>((cz * dy + cy) * dx + cx);
  values[i] = i;
}

/// cell_begin[c] = first sorted index whose key >= c, for c in [0, cells].
__global__ void cell_begin_kernel(const std::uint32_t* sorted_keys, std::uint32_t n, std::uint32_t cells,
                                  std::uint32_t* cell_begin) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i > n) return;
  const std::uint32_t lo = i == 0 ? 0 : sorted_keys[i - 1] + 1;
  const std::uint32_t hi = i == n ? cells : sorted_keys[i];
  for (std::uint32_t c = lo; c <= hi && c <= cells; ++c) cell_begin[c] = i;
}

/// position_mass = (x, y, z, m) for every particle.
template <class Real>
__global__ void pack_position_mass_kernel(ParticleView<Real> p) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < p.n) p.position_mass[i] = {p.x[i], p.y[i], p.z[i], p.mass[i]};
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
__global__ void bounding_box_kernel(const Real* x, const Real* y, const Real* z, std::uint32_t n, int* box) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const float c[3] = {static_cast<float>(x[i]), static_cast<float>(y[i]), static_cast<float>(z[i])};
  for (int a = 0; a < 3; ++a) {
    atomicMin(box + a, float_to_ordered(c[a]));
    atomicMax(box + 3 + a, float_to_ordered(c[a]));
  }
}

// ---------------------------------------------------------------------------------------
// Diagnostics: energy and momentum sums in double.

template <class Real, int kBlock>
__global__ void __launch_bounds__(kBlock) energy_kernel(ParticleView<Real> p, DruckerPragerMaterial<Real> material,
                                                        Real gravity, EnergySums* sums) {
  const std::uint32_t i = blockIdx.x * kBlock + threadIdx.x;
  double ke = 0, pe = 0, el = 0, px = 0, py = 0, pz = 0;
  if (i < p.n) {
    const Sym3<Real> s{p.sxx[i], p.syy[i], p.szz[i], p.sxy[i], p.syz[i], p.sxz[i]};
    const double m = static_cast<double>(p.mass[i]);
    el = m / static_cast<double>(p.density[i]) * static_cast<double>(elastic_energy_density(s, material));
    if (tag_kind(p.tag[i]) == kSoil) {
      const double vx = p.vx[i], vy = p.vy[i], vz = p.vz[i];
      const double v2 = vx * vx + vy * vy + vz * vz;
      if (!isfinite(v2) || !isfinite(static_cast<double>(s.zz))) atomicAdd(&sums->non_finite, 1);
      ke = 0.5 * m * v2;
      pe = m * static_cast<double>(gravity) * static_cast<double>(p.z[i]);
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
