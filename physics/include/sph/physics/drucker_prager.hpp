#pragma once
// Drucker-Prager elastoplastic stress update with the Jaumann stress rate
// (paper Eqs. 3, 9-11, 21-22) and the stress return of Bui et al. (2008).
// Sign convention: tension positive. I1 = tr(sigma), J2 = s:s/2, s = dev(sigma).
//
// One update over a time step dt for a given velocity gradient L (constant over the step):
//  1. Rate (Eq. 21):
//       dsigma/dt = (w sigma - sigma w) + 2G e_dot + K tr(eps_dot) I
//                   - lambda_dot [3 a_psi K I + (G / sqrt(J2)) s]
//     with eps_dot = sym(L), w = skew(L), e_dot = dev(eps_dot), and (Eq. 22)
//       lambda_dot = (3 a_phi K tr(eps_dot) + (G/sqrt(J2)) s:eps_dot) / (9 a_phi a_psi K + G)
//     applied only on the yield surface (f >= -tol) and when loading (lambda_dot > 0).
//  2. Second-order (midpoint) integration of that rate: sigma_half = sigma + dt/2 rate(sigma),
//     sigma_trial = sigma + dt rate(sigma_half).
//  3. Return of inadmissible stress (Bui et al. 2008):
//     (a) tension cracking: if -a_phi I1 + k_c < 0, shift the mean stress to I1 = k_c / a_phi;
//     (b) scaling back: if sqrt(J2) > k_c - a_phi I1, scale s by r = (k_c - a_phi I1)/sqrt(J2)
//         (keeps I1 and the Lode angle).
//
// Accumulated plastic strain (equivalent deviatoric plastic strain):
//     eps_p_bar += sqrt(2/3 de_p : de_p),
//     de_p = lambda_dot dt s_half / (2 sqrt(J2_half))      (plastic-multiplier part, dg/ds)
//          + (s_trial - s_final) / (2G)                     (scaling-back correction)
// Plastic work density (energy dissipated per unit volume over the step), as the part of the
// stress power that the elastic energy does not store:
//     w_p = (sigma^n + sigma^{n+1})/2 : D dt - [e(sigma^{n+1}) - e(sigma^n)],
//     e = J2/(2G) + I1^2/(18K)   (elastic_energy_density below),
// on steps with plastic flow or a return (0 on elastic steps). The trapezoidal stress power is
// exactly what the kick-drift-kick momentum pass delivers to the particle, and the Jaumann
// rotation does no work, so this closes the energy budget; evaluating the flow rule's
// dissipation at the rate's midpoint stress instead over-counts it near the apex, where the
// return resets the stress every step.
#include "sph/physics/material.hpp"
#include "sph/physics/tensor.hpp"

namespace sph {

template <class T>
struct StressUpdate {
  Sym3<T> stress;                  ///< admissible stress at the end of the step
  T plastic_strain_increment{0};   ///< increment of the accumulated plastic strain
  T plastic_work_density{0};       ///< plastic dissipation per unit volume over the step (J/m^3)
};

/// Yield function f = sqrt(J2) + a_phi I1 - k_c (Eq. 10).
template <class T>
SPH_HD T yield_function(const Sym3<T>& stress, const DruckerPragerMaterial<T>& m) {
  const Sym3<T> s = deviator(stress);
  return math::sqrt(j2_of_deviator(s)) + m.alpha_phi * stress.trace() - m.k_c;
}

/// Tolerance on f used to decide "on the yield surface": a few ulps of the stress scale.
template <class T>
SPH_HD T yield_tolerance(const Sym3<T>& stress, const DruckerPragerMaterial<T>& m) {
  const T eps = sizeof(T) == 4 ? T(1.1920929e-7) : T(2.220446049250313e-16);
  const T scale = m.k_c + math::fabs(m.alpha_phi * stress.trace()) +
                  math::sqrt(j2_of_deviator(deviator(stress)));
  return T(64) * eps * scale;
}

namespace dp_detail {

template <class T>
struct Rate {
  Sym3<T> stress_rate;
  T lambda_dot{0};  ///< plastic multiplier rate (0 when elastic)
  Sym3<T> s;        ///< deviator at which the rate was evaluated
  T sqrt_j2{0};
};

template <class T>
SPH_HD Rate<T> stress_rate(const Sym3<T>& stress, const Sym3<T>& strain_rate, const Spin3<T>& spin,
                           const DruckerPragerMaterial<T>& m) {
  Rate<T> r;
  const T vol_rate = strain_rate.trace();
  const Sym3<T> dev_rate = deviator(strain_rate);
  r.stress_rate = jaumann_rotation(stress, spin) + T(2) * m.shear_modulus * dev_rate +
                  Sym3<T>::identity(m.bulk_modulus * vol_rate);
  r.s = deviator(stress);
  r.sqrt_j2 = math::sqrt(j2_of_deviator(r.s));
  if (yield_function(stress, m) >= -yield_tolerance(stress, m)) {
    // At the apex the deviator is rounding noise: treat sqrt(J2) below round-off as zero, so
    // that G/sqrt(J2) does not amplify noise into a spurious flow direction.
    const T g_over_sqrt_j2 = r.sqrt_j2 > yield_tolerance(stress, m) ? m.shear_modulus / r.sqrt_j2 : T(0);
    const T lambda_dot =
        (T(3) * m.alpha_phi * m.bulk_modulus * vol_rate + g_over_sqrt_j2 * ddot(r.s, dev_rate)) /
        (T(9) * m.alpha_phi * m.alpha_psi * m.bulk_modulus + m.shear_modulus);
    if (lambda_dot > T(0)) {
      r.lambda_dot = lambda_dot;
      if (g_over_sqrt_j2 == T(0)) r.sqrt_j2 = T(0);
      r.stress_rate = r.stress_rate - lambda_dot * (Sym3<T>::identity(T(3) * m.alpha_psi * m.bulk_modulus) +
                                                    g_over_sqrt_j2 * r.s);
    }
  }
  return r;
}

}  // namespace dp_detail

/// Returns an inadmissible stress to the Drucker-Prager cone (tension cracking, then
/// scaling back). The result satisfies f <= 0 up to rounding.
template <class T>
SPH_HD Sym3<T> return_to_yield_surface(Sym3<T> stress, const DruckerPragerMaterial<T>& m) {
  if (m.alpha_phi > T(0)) {
    const T i1 = stress.trace();
    if (-m.alpha_phi * i1 + m.k_c < T(0)) {
      const T shift = (i1 - m.k_c / m.alpha_phi) / T(3);
      stress.xx -= shift;
      stress.yy -= shift;
      stress.zz -= shift;
    }
  }
  const T i1 = stress.trace();
  const Sym3<T> s = deviator(stress);
  const T sqrt_j2 = math::sqrt(j2_of_deviator(s));
  const T radius = m.k_c - m.alpha_phi * i1;  // >= 0 after tension cracking
  if (sqrt_j2 > radius) {
    const T r = radius > T(0) ? radius / sqrt_j2 : T(0);
    const T p = i1 / T(3);
    return {r * s.xx + p, r * s.yy + p, r * s.zz + p, r * s.xy, r * s.yz, r * s.xz};
  }
  return stress;
}

/// Elastic strain energy density of a stress state, e = J2/(2G) + I1^2/(18K).
template <class T>
SPH_HD T elastic_energy_density(const Sym3<T>& stress, const DruckerPragerMaterial<T>& m) {
  const Sym3<T> s = deviator(stress);
  const T i1 = stress.trace();
  return j2_of_deviator(s) / (T(2) * m.shear_modulus) + i1 * i1 / (T(18) * m.bulk_modulus);
}

/// One constitutive step: stress from `stress` over dt under the velocity gradient L.
template <class T>
SPH_HD StressUpdate<T> drucker_prager_update(const Sym3<T>& stress, const Mat3<T>& velocity_gradient, T dt,
                                             const DruckerPragerMaterial<T>& m) {
  const Sym3<T> strain_rate = symmetric_part(velocity_gradient);
  const Spin3<T> spin = skew_part(velocity_gradient);

  const auto rate0 = dp_detail::stress_rate(stress, strain_rate, spin, m);
  const Sym3<T> stress_half = stress + (T(0.5) * dt) * rate0.stress_rate;
  const auto rate_half = dp_detail::stress_rate(stress_half, strain_rate, spin, m);
  const Sym3<T> trial = stress + dt * rate_half.stress_rate;

  StressUpdate<T> out;
  out.stress = return_to_yield_surface(trial, m);

  // Plastic deviatoric strain increment (see header comment).
  const T two_g = T(2) * m.shear_modulus;
  Sym3<T> dep = (T(1) / two_g) * (deviator(trial) - deviator(out.stress));
  const bool returned = ddot(trial - out.stress, trial - out.stress) > T(0);
  if (rate_half.lambda_dot > T(0) && rate_half.sqrt_j2 > T(0))  // zero at the apex (see stress_rate)
    dep = dep + (rate_half.lambda_dot * dt * T(0.5) / rate_half.sqrt_j2) * rate_half.s;
  out.plastic_strain_increment = math::sqrt(T(2) / T(3) * ddot(dep, dep));
  if (rate_half.lambda_dot > T(0) || rate0.lambda_dot > T(0) || returned) {
    out.plastic_work_density = T(0.5) * dt * ddot(stress + out.stress, strain_rate) -
                               (elastic_energy_density(out.stress, m) - elastic_energy_density(stress, m));
  }
  return out;
}


}  // namespace sph
