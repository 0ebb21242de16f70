#pragma once
// Artificial viscosity (paper Eq. 18) and artificial stress (Eqs. 19-20, Gray, Monaghan &
// Swift 2001), the two stabilising terms of the momentum equation (16).
#include "sph/physics/eigen_sym3.hpp"
#include "sph/physics/tensor.hpp"

namespace sph {

/// Monaghan artificial viscosity Pi_ij (Eq. 18):
///   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij   if v_ij . x_ij < 0, else 0,
///   mu_ij = h v_ij . x_ij / (r_ij^2 + 0.01 h^2).
/// (The paper has beta = 0; the quadratic term is kept as an option.)
template <class T>
SPH_HD T artificial_viscosity(T v_dot_x, T r2, T h, T mean_sound_speed, T mean_density, T alpha, T beta) {
  if (v_dot_x >= T(0)) return T(0);
  const T mu = h * v_dot_x / (r2 + T(0.01) * h * h);
  return (-alpha * mean_sound_speed * mu + beta * mu * mu) / mean_density;
}

/// Artificial stress tensor R_i of one particle (Eq. 20): in the principal frame of sigma_i,
///   R'_a = -epsilon sigma'_a / rho_i^2  for tensile sigma'_a > 0, else 0,
/// rotated back to the global frame.
template <class T>
SPH_HD Sym3<T> artificial_stress(const Sym3<T>& stress, T density, T epsilon) {
  // Fast exit: a tensor with no positive eigenvalue has R = 0. Gershgorin bound on the
  // largest eigenvalue: if every row's diagonal plus off-diagonal magnitudes is <= 0, none is.
  const T g0 = stress.xx + math::fabs(stress.xy) + math::fabs(stress.xz);
  const T g1 = stress.yy + math::fabs(stress.xy) + math::fabs(stress.yz);
  const T g2 = stress.zz + math::fabs(stress.xz) + math::fabs(stress.yz);
  if (g0 <= T(0) && g1 <= T(0) && g2 <= T(0)) return Sym3<T>{};
  const SymEigen3<T> e = eigen_decompose(stress);
  const T scale = -epsilon / (density * density);
  T d[3];
  for (int k = 0; k < 3; ++k) d[k] = e.value[k] > T(0) ? scale * e.value[k] : T(0);
  return recompose(e, d);
}

/// F_ij^n with F_ij = W(r_ij) / W(dp) (Eq. 16 and text below it).
template <class T>
SPH_HD T artificial_stress_factor(T w_r, T inv_w_dp, T exponent) {
  const T f = w_r * inv_w_dp;
  return f > T(0) ? math::pow(f, exponent) : T(0);
}

}  // namespace sph
