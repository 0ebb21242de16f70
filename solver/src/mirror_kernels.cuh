#pragma once
// Symmetry planes on the device (scene domain.symmetry; the rules: sph/physics/symmetry.hpp;
// the host side: gpu_engine_mirror.cu). A ghost is a mirror image of an owned particle near a
// plane, flagged in its tag like a subdomain's ghost: the neighbour passes read it, nothing
// integrates it.
#include <cstdint>

#include "device_views.cuh"
#include "sph/particles/particle_kind.hpp"
#include "sph/physics/symmetry.hpp"

namespace sph::solver {

/// What mirror_particle copies: the neighbour fields of pass A (position with its low words,
/// mass, velocity, density; the low-word 4-vector carries pass A's new density along), also
/// those of pass B (stress, R), or every field (at a sort: acceleration and plastic strain too).
enum class MirrorFields : int { kinematics = 0, stresses = 1, everything = 2 };

/// Particle `to` becomes the mirror image of particle `from` across `mask` (to == from: in place).
/// The position is reflected in double from high plus low word and split again, so that a ghost
/// is the image of the whole compensated position (sph/physics/compensated_sum.hpp).
template <class Real>
__device__ inline void mirror_particle(const ParticleView<Real>& p, std::uint32_t to, std::uint32_t from,
                                       MirrorMask mask, const MirrorPlanes<double>& planes, MirrorFields what) {
  Real4<Real> pm = p.position_mass[from];
  Real4<Real> low = p.position_low_density_next[from];
  const Vec3<double> full{static_cast<double>(pm.x) + static_cast<double>(low.x),
                          static_cast<double>(pm.y) + static_cast<double>(low.y),
                          static_cast<double>(pm.z) + static_cast<double>(low.z)};
  const Vec3<double> image = mirror_point(full, mask, planes);
  pm.x = static_cast<Real>(image.x);
  pm.y = static_cast<Real>(image.y);
  low.x = static_cast<Real>(image.x - static_cast<double>(pm.x));
  low.y = static_cast<Real>(image.y - static_cast<double>(pm.y));
  p.position_mass[to] = pm;
  p.position_low_density_next[to] = low;
  Real4<Real> vd = p.velocity_density[from];
  const Vec3<Real> v = mirror_vector(Vec3<Real>{vd.x, vd.y, vd.z}, mask);
  vd.x = v.x;
  vd.y = v.y;
  p.velocity_density[to] = vd;
  if (what == MirrorFields::kinematics) return;
  Real4<Real> a = p.stress_a[from], b = p.stress_b[from], c = p.stress_c[from];
  const Sym3<Real> s = mirror_tensor(stress_of<Real>(a, b), mask);
  const Sym3<Real> r = mirror_tensor(artificial_stress_of<Real>(b, c), mask);
  p.stress_a[to] = {s.xx, s.yy, s.zz, s.xy};
  p.stress_b[to] = {s.yz, s.xz, r.xx, r.yy};
  p.stress_c[to] = {r.zz, r.xy, r.yz, r.xz};
  if (what == MirrorFields::stresses) return;
  Real4<Real> acc = p.acceleration_strain[from];
  const Vec3<Real> av = mirror_vector(Vec3<Real>{acc.x, acc.y, acc.z}, mask);
  acc.x = av.x;
  acc.y = av.y;
  p.acceleration_strain[to] = acc;
}

/// Folds every owned soil particle that crossed a plane back as its mirror image.
template <class Real>
__global__ void mirror_fold_kernel(ParticleView<Real> p, MirrorPlanes<double> planes) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  const std::uint32_t tag = p.tag[i];
  if (tag_is_ghost(tag) || tag_kind(tag) != static_cast<std::uint8_t>(ParticleKind::soil)) return;
  const Real4<Real> pm = p.position_mass[i];
  const Real4<Real> low = p.position_low_density_next[i];
  const double x = static_cast<double>(pm.x) + static_cast<double>(low.x);
  const double y = static_cast<double>(pm.y) + static_cast<double>(low.y);
  const MirrorMask mask =
      static_cast<MirrorMask>((planes.x && x < planes.x0 ? kMirrorX : 0) | (planes.y && y < planes.y0 ? kMirrorY : 0));
  if (mask != 0) mirror_particle(p, i, i, mask, planes, MirrorFields::everything);
}

/// flags[i] = 1 for an owned particle (not a ghost) when `ghosts` is false; with `ghosts`, for
/// an owned particle within `radius` of every plane of `mask`.
template <class Real>
__global__ void mirror_flags_kernel(ParticleView<Real> p, MirrorPlanes<double> planes, double radius, MirrorMask mask,
                                    bool ghosts, std::uint32_t* flags) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  const bool owned = !tag_is_ghost(p.tag[i]);
  if (!ghosts) {
    flags[i] = owned ? 1u : 0u;
    return;
  }
  const Real4<Real> pm = p.position_mass[i];
  const Real4<Real> low = p.position_low_density_next[i];  // the whole position, as the CPU engine's test
  const bool near_x = static_cast<double>(pm.x) + static_cast<double>(low.x) - planes.x0 < radius;
  const bool near_y = static_cast<double>(pm.y) + static_cast<double>(low.y) - planes.y0 < radius;
  flags[i] = owned && ((mask & kMirrorX) == 0 || near_x) && ((mask & kMirrorY) == 0 || near_y) ? 1u : 0u;
}

/// out[offsets[i]] = i for every flagged i (offsets: the exclusive sum of the flags).
__global__ inline void mirror_scatter_kernel(const std::uint32_t* flags, const std::uint32_t* offsets, std::uint32_t n,
                                             std::uint32_t* out) {
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n && flags[i] != 0) out[offsets[i]] = i;
}

/// Ghost g = particle owned + g, the image of sources[g] across masks[g] (every field).
template <class Real>
__global__ void mirror_append_kernel(ParticleView<Real> p, const std::uint32_t* sources, const MirrorMask* masks,
                                     std::uint32_t ghosts, std::uint32_t owned, MirrorPlanes<double> planes) {
  const std::uint32_t g = blockIdx.x * blockDim.x + threadIdx.x;
  if (g >= ghosts) return;
  const std::uint32_t from = sources[g], to = owned + g;
  mirror_particle(p, to, from, masks[g], planes, MirrorFields::everything);
  p.tag[to] = with_ghost_flag(p.tag[from], true);
  p.id[to] = p.id[from];
}

/// After the sort (`where`: the sorted position of each pre-sort index): where ghost g and its
/// source now sit.
__global__ inline void mirror_locate_kernel(const std::uint32_t* where, const std::uint32_t* sources, std::uint32_t ghosts,
                                            std::uint32_t owned, std::uint32_t* source_at, std::uint32_t* ghost_at) {
  const std::uint32_t g = blockIdx.x * blockDim.x + threadIdx.x;
  if (g >= ghosts) return;
  source_at[g] = where[sources[g]];
  ghost_at[g] = where[owned + g];
}

/// Before a pass: every ghost the image of its source's current fields.
template <class Real>
__global__ void mirror_refresh_kernel(ParticleView<Real> p, const std::uint32_t* source_at, const std::uint32_t* ghost_at,
                                      const MirrorMask* masks, std::uint32_t ghosts, MirrorPlanes<double> planes,
                                      MirrorFields what) {
  const std::uint32_t g = blockIdx.x * blockDim.x + threadIdx.x;
  if (g < ghosts) mirror_particle(p, ghost_at[g], source_at[g], masks[g], planes, what);
}

}  // namespace sph::solver
