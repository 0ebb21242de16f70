#pragma once
// Pairwise SPH sums of the governing equations, written once for both engines.
// Notation: x_ij = x_i - x_j, v_ij = v_i - v_j, gradW = grad_i W_ij = F(r) x_ij.
#include "sph/physics/artificial_terms.hpp"
#include "sph/physics/tensor.hpp"

namespace sph {

/// Contribution of neighbour j to particle i's velocity gradient (Eqs. 23-24, as the full
/// tensor L_ab = sum_j (m_j / rho_j) (v_j - v_i)_a dW/dx_i,b) and to its density rate
/// (Eq. 15: drho_i/dt = sum_j m_j v_ij . gradW).
template <class T>
SPH_HD void accumulate_velocity_gradient(Mat3<T>& velocity_gradient, T& density_rate, T m_j, T rho_j,
                                         Vec3<T> v_ij, Vec3<T> grad_w) {
  add_outer(velocity_gradient, -m_j / rho_j, v_ij, grad_w);
  density_rate += m_j * dot(v_ij, grad_w);
}

/// Per-particle quantities read by the momentum pair term.
template <class T>
struct MomentumPoint {
  Vec3<T> position, velocity;
  T density;
  T sound_speed;
  Sym3<T> stress;
  Sym3<T> artificial_stress;  ///< R (Eq. 20)
};

/// Numerical parameters of the momentum pair term.
template <class T>
struct MomentumParameters {
  T smoothing_length;
  T viscosity_alpha, viscosity_beta;
  T artificial_stress_exponent;  ///< n of F_ij^n
  T inv_w_dp;                     ///< 1 / W(dp, h)
  T repulsion_strength = T(0);    ///< D of the repulsive layer (m^2/s^2; boundary/repulsive_layer.hpp), 0: none
  T repulsion_range = T(0);       ///< its r0 (m)
};

/// Result of one pair evaluation for particle i. The two power terms, times m_i, are the
/// rates of work done ON particle i by the pair's viscous and artificial-stress forces;
/// summed over moving particles they give the energy those terms exchange (walls do not
/// move, so they receive no work).
template <class T>
struct MomentumPair {
  Vec3<T> acceleration;        ///< contribution to dv_i/dt
  Vec3<T> viscous_acceleration;           ///< its artificial-viscosity part, -m_j Pi_ij gradW
  Vec3<T> artificial_stress_acceleration; ///< its artificial-stress part, m_j F^n (R_i + R_j) gradW
  T viscous_power = T(0);           ///< v_i . a_visc = -m_j Pi_ij v_i . gradW
  T artificial_stress_power = T(0); ///< v_i . a_as = m_j F^n v_i . (R_i + R_j) gradW
};

/// What the pair term of Eq. (16) has the same for i and for j: the bracket
///   B_ij = (sigma_i + sigma_j)/(rho_i rho_j) - Pi_ij I + F_ij^n (R_i + R_j),
/// and its parts Pi_ij and F_ij^n (R_i + R_j). B_ji = B_ij bit for bit (every input enters
/// symmetrically: sums, products and v_ij . x_ij = v_ji . x_ji are commutative or exact under
/// negation), and grad_j W_ji = -grad_i W_ij exactly, so a loop that visits each pair once
/// (the CPU engine's symmetric pair loop) gives both particles exactly the terms a loop over
/// each particle's neighbours gives them: a_ij = m_j B gradW, a_ji = -(m_i B gradW).
template <class T>
struct MomentumPairShared {
  Sym3<T> bracket;                   ///< B_ij
  T viscosity = T(0);                ///< Pi_ij
  T artificial_stress_factor = T(0); ///< F_ij^n (0 without the artificial stress)
  Sym3<T> artificial_stress_sum;     ///< R_i + R_j
};

template <class T, bool ArtificialStress = true>
SPH_HD MomentumPairShared<T> momentum_pair_shared(const MomentumPoint<T>& pi, const MomentumPoint<T>& pj, T w_r,
                                                  const MomentumParameters<T>& prm) {
  const Vec3<T> x_ij = pi.position - pj.position;
  const Vec3<T> v_ij = pi.velocity - pj.velocity;
  MomentumPairShared<T> out;
  out.viscosity = artificial_viscosity(dot(v_ij, x_ij), norm2(x_ij), prm.smoothing_length,
                                       T(0.5) * (pi.sound_speed + pj.sound_speed),
                                       T(0.5) * (pi.density + pj.density), prm.viscosity_alpha, prm.viscosity_beta);
  const T inv_rho_ij = T(1) / (pi.density * pj.density);
  out.bracket = inv_rho_ij * (pi.stress + pj.stress) + Sym3<T>::identity(-out.viscosity);
  if constexpr (ArtificialStress) {
    out.artificial_stress_factor = artificial_stress_factor(w_r, prm.inv_w_dp, prm.artificial_stress_exponent);
    out.artificial_stress_sum = pi.artificial_stress + pj.artificial_stress;
    out.bracket = out.bracket + out.artificial_stress_factor * out.artificial_stress_sum;
  } else {
    (void)w_r;
  }
  return out;
}

/// Momentum equation (16):
///   dv_i/dt += m_j [ (sigma_i + sigma_j)/(rho_i rho_j) - Pi_ij I + F_ij^n (R_i + R_j) ] . gradW.
/// The bracket is symmetric in (i, j) and gradW antisymmetric, so m_i a_ij = -m_j a_ji exactly.
/// ArtificialStress = false (a run with epsilon = 0, formulation.hpp): the R term is not computed.
template <class T, bool ArtificialStress = true>
SPH_HD MomentumPair<T> momentum_pair(const MomentumPoint<T>& pi, const MomentumPoint<T>& pj, T m_j, T w_r,
                                     Vec3<T> grad_w, const MomentumParameters<T>& prm) {
  const MomentumPairShared<T> s = momentum_pair_shared<T, ArtificialStress>(pi, pj, w_r, prm);
  MomentumPair<T> out;
  if constexpr (ArtificialStress) {
    const Vec3<T> r_grad_w = mul(s.artificial_stress_sum, grad_w);
    out.artificial_stress_acceleration = (m_j * s.artificial_stress_factor) * r_grad_w;
    out.artificial_stress_power = m_j * s.artificial_stress_factor * dot(pi.velocity, r_grad_w);
  }
  out.acceleration = m_j * mul(s.bracket, grad_w);
  out.viscous_acceleration = (-m_j * s.viscosity) * grad_w;
  out.viscous_power = -m_j * s.viscosity * dot(pi.velocity, grad_w);
  return out;
}

}  // namespace sph
