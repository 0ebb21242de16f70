#pragma once
// Plain views of the device particle arrays (structure of arrays), passed by value to
// kernels, and the small per-step records shared between host and device.
#include <cstdint>

#include "sph/physics/rigid_body.hpp"
#include "sph/physics/tensor.hpp"

namespace sph::solver {

/// Packed kind (low 7 bits), ghost flag (bit 7) and body index (high 24 bits; 0xFFFFFF for
/// none). A ghost (a read-only copy of another subdomain's particle, gpu_domain.hpp) is read by
/// the neighbour loops and skipped by every kernel that integrates, updates or sums.
constexpr std::uint32_t kGhostTagBit = 0x80;
__host__ __device__ inline std::uint32_t pack_tag(std::uint8_t kind, std::int32_t body) {
  return static_cast<std::uint32_t>(kind) | (static_cast<std::uint32_t>(body < 0 ? 0xFFFFFF : body) << 8);
}
__host__ __device__ inline std::uint8_t tag_kind(std::uint32_t tag) { return static_cast<std::uint8_t>(tag & 0x7F); }
__host__ __device__ inline bool tag_is_ghost(std::uint32_t tag) { return (tag & kGhostTagBit) != 0; }
__host__ __device__ inline std::uint32_t with_ghost_flag(std::uint32_t tag, bool ghost) {
  return ghost ? (tag | kGhostTagBit) : (tag & ~kGhostTagBit);
}
__host__ __device__ inline std::int32_t tag_body(std::uint32_t tag) {
  const std::uint32_t b = tag >> 8;
  return b == 0xFFFFFF ? -1 : static_cast<std::int32_t>(b);
}

/// Four packed reals (16 bytes in float, 32 in double): one load per neighbour candidate.
template <class Real> struct Packed4;
template <> struct Packed4<float> { using type = float4; };
template <> struct Packed4<double> { using type = double4_32a; };
template <class Real> using Real4 = typename Packed4<Real>::type;

/// Device particle state as packed 4-vectors (16 bytes each in float), so that a neighbour's
/// data arrive in few wide loads:
///   position_mass (x, y, z, m)         velocity_density (vx, vy, vz, rho)
///   stress_a (sxx, syy, szz, sxy)      stress_b (syz, sxz, Rxx, Ryy)   stress_c (Rzz, Rxy, Ryz, Rxz)
///   acceleration_strain (ax, ay, az, accumulated plastic strain)
///   position_low_density_next (low words of x, y, z; pass A's new density)
/// R is the artificial stress (Eq. 20). The position is position_mass.xyz + the low words
/// (compensated drift, sph/physics/compensated_sum.hpp); neighbour searches read the high words
/// alone. The new density waits there until the following drift folds it into velocity_density
/// (neighbours read rho during pass A).
template <class Real>
struct ParticleView {
  Real4<Real>* position_mass;
  Real4<Real>* velocity_density;
  Real4<Real>* stress_a;
  Real4<Real>* stress_b;
  Real4<Real>* stress_c;
  Real4<Real>* acceleration_strain;
  Real4<Real>* position_low_density_next;
  std::uint32_t* tag;
  std::int32_t* id;
  std::uint32_t n;
};

template <class Real>
__host__ __device__ inline Sym3<Real> stress_of(const Real4<Real>& a, const Real4<Real>& b) {
  return {a.x, a.y, a.z, a.w, b.x, b.y};
}
template <class Real>
__host__ __device__ inline Sym3<Real> artificial_stress_of(const Real4<Real>& b, const Real4<Real>& c) {
  return {b.z, b.w, c.x, c.y, c.z, c.w};
}

/// Cell grid of the last sort: particle i lies (at sort time) in cell cell_key[i] >>
/// octant_bits; the particles of cells [a, b] along one x-row are the contiguous range
/// [cell_begin[a], cell_begin[b + 1]). With octant_bits = 3 the low bits of the key order the
/// particles of a cell by octant (GpuEngineOptions::sort_by_octant). Candidates of a particle
/// are the cells within `reach` of its own along each axis.
struct CellView {
  const std::uint32_t* cell_key;
  const std::uint32_t* cell_begin;  ///< size cells + 1
  int dims[3];
  int octant_bits;
  int reach;  ///< cells scanned on each side: cell size = (2h + margin) / reach
};

/// Body pose and velocity as the particle kernels need it (world frame, double on host,
/// Real on device).
template <class Real>
struct BodyPose {
  Vec3<Real> position;
  Quaternion<Real> orientation;
  Vec3<Real> velocity;
  Vec3<Real> angular_velocity;
  Vec3<Real> acceleration;  ///< linear, F/M + g under the motion (EngineCore::body_acceleration)
};

constexpr int kMaxBodies = 16;

/// Reductions of one step, written by kernels with atomics, read by the host once a step.
struct StepScalars {
  unsigned int max_speed2_bits;   ///< soil |v^{n+1}|^2 as float bits (non-negative floats order as ints)
  unsigned int max_accel2_bits;   ///< soil |a^{n+1}|^2
  double plastic_work;            ///< sum (m/rho) w_p over the step
  double viscous_power;           ///< P of the viscous term: sum m v . a_visc (pair_term_work.hpp)
  double viscous_along_acceleration;  ///< its Q: sum over soil of m a . a_visc
  double artificial_stress_power; ///< P of the artificial stress: sum m v . a_as
  double artificial_stress_along_acceleration;  ///< its Q
  double damping_removed;         ///< kinetic energy removed by settling damping
  double wall_force[3];           ///< sum over walls of m a (action of the rest on the walls)
  double body[kMaxBodies][6];     ///< force and torque on each body
  double body_axial_parts[kMaxBodies][3];  ///< each body's F_z parts: viscosity, artificial stress, repulsion
  /// Particles the watchdog flagged in pass B (sph/physics/state_checks.hpp): every particle
  /// whose new stress is not finite or new density not finite or not positive, every soil
  /// particle whose position is not finite or coming velocity not finite or above the bound.
  unsigned int unstable_count;
};

/// Whole-system sums for diagnostics (double).
struct EnergySums {
  double kinetic_soil, gravitational_soil, elastic, momentum[3];
  unsigned int max_speed2_bits;
  int non_finite;
};

}  // namespace sph::solver
