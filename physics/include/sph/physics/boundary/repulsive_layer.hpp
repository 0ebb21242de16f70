#pragma once
// The repulsive layer, an option on every boundary treatment (numerics.boundary_repulsion):
// Monaghan's (1994) Lennard-Jones-type boundary force in the form Bui, Fukagawa, Sako & Ohno
// (2008, Int. J. Numer. Anal. Meth. Geomech. 32, Eq. 37) use at soil-wall contacts:
//   f(r) = D [ (r0/r)^12 - (r0/r)^4 ] x_ij / r^2   for r < r0, else 0,
// r0 the initial particle spacing (range_dp x dp), D (m^2/s^2) "of the same scale as the square
// of the largest velocity". Per unit mass on equal masses; for a pair of masses m_i, m_j the
// force on i is F_ij = f 2 m_i m_j / (m_i + m_j), so m_i a_ij = -m_j a_ji exactly. It acts only
// between a soil particle and a wall or body particle, and only pushes (r < r0 gives f along x_ij).
#include "sph/physics/boundary/pair_side.hpp"
#include "sph/physics/config.hpp"
#include "sph/physics/tensor.hpp"

namespace sph {

/// The repulsive layer's acceleration of i by j (m/s^2); zero unless soil-boundary, r < range
/// and strength > 0.
template <class T>
SPH_HD Vec3<T> repulsive_acceleration(PairSide i, PairSide j, const Vec3<T>& x_ij, T r, T m_i, T m_j, T strength,
                                      T range) {
  if (!(strength > T(0)) || !(r < range) || i.is(ParticleKind::soil) == j.is(ParticleKind::soil)) return Vec3<T>{};
  const T q2 = (range / r) * (range / r);
  const T q4 = q2 * q2;
  const T phi = q4 * q4 * q4 - q4;  // (r0/r)^12 - (r0/r)^4
  return (strength * phi / (r * r) * T(2) * m_j / (m_i + m_j)) * x_ij;
}

}  // namespace sph
