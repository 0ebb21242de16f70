#pragma once
// Elastic and Drucker-Prager material constants (paper Eqs. 4-5, 12-14).
#include <cmath>

#include "sph/physics/config.hpp"

namespace sph {

/// How the Drucker-Prager cone is matched to the Mohr-Coulomb parameters (phi, c).
enum class DpMatching {
  triaxial_compression,  ///< outer cone, paper Eqs. (12)-(14): a = 2 sin(phi) / (sqrt3 (3 - sin(phi)))
  triaxial_extension,    ///< inner cone: a = 2 sin(phi) / (sqrt3 (3 + sin(phi)))
  plane_strain,          ///< a = tan(phi) / sqrt(9 + 12 tan^2(phi)), k = 3c / sqrt(9 + 12 tan^2(phi))
};

/// Material constants used by the constitutive update, in SI units (Pa).
template <class T>
struct DruckerPragerMaterial {
  T shear_modulus;   ///< G = E / (2 (1 + nu)), Eq. (5)
  T bulk_modulus;    ///< K = E / (3 (1 - 2 nu)), Eq. (4)
  T alpha_phi;       ///< friction coefficient of the yield function f = sqrt(J2) + a_phi I1 - k_c
  T k_c;             ///< cohesion term of the yield function
  T alpha_psi;       ///< dilatancy coefficient of the plastic potential g = sqrt(J2) + a_psi I1
  /// Apex of the cone, I1 = k_c / alpha_phi (tension-cracking limit); infinite for alpha_phi = 0.
  SPH_HD T apex_i1() const { return k_c / alpha_phi; }
};

/// Builds the constants from engineering parameters. Angles in radians; E and c in Pa.
/// Host-only (it is evaluated once per run); double precision, cast to T by the caller.
inline DruckerPragerMaterial<double> make_drucker_prager(double youngs_modulus, double poisson_ratio,
                                                        double friction_angle, double cohesion,
                                                        double dilatancy_angle, DpMatching matching) {
  const double sqrt3 = 1.7320508075688772;
  DruckerPragerMaterial<double> m{};
  m.shear_modulus = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  m.bulk_modulus = youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio));
  auto alpha_of = [&](double angle) {
    const double s = std::sin(angle);
    switch (matching) {
      case DpMatching::triaxial_extension: return 2.0 * s / (sqrt3 * (3.0 + s));
      case DpMatching::plane_strain: {
        const double t = std::tan(angle);
        return t / std::sqrt(9.0 + 12.0 * t * t);
      }
      case DpMatching::triaxial_compression:
      default: return 2.0 * s / (sqrt3 * (3.0 - s));
    }
  };
  m.alpha_phi = alpha_of(friction_angle);
  m.alpha_psi = alpha_of(dilatancy_angle);
  const double sphi = std::sin(friction_angle), cphi = std::cos(friction_angle);
  switch (matching) {
    case DpMatching::triaxial_extension: m.k_c = 6.0 * cohesion * cphi / (sqrt3 * (3.0 + sphi)); break;
    case DpMatching::plane_strain: {
      const double t = std::tan(friction_angle);
      m.k_c = 3.0 * cohesion / std::sqrt(9.0 + 12.0 * t * t);
      break;
    }
    case DpMatching::triaxial_compression:
    default: m.k_c = 6.0 * cohesion * cphi / (sqrt3 * (3.0 - sphi)); break;
  }
  return m;
}

template <class T>
DruckerPragerMaterial<T> cast_material(const DruckerPragerMaterial<double>& m) {
  return {T(m.shear_modulus), T(m.bulk_modulus), T(m.alpha_phi), T(m.k_c), T(m.alpha_psi)};
}

/// P-wave (constrained-modulus) sound speed c_s = sqrt((K + 4G/3) / rho), used by the
/// artificial viscosity (18) and the CFL limit.
inline double p_wave_speed(const DruckerPragerMaterial<double>& m, double density) {
  return std::sqrt((m.bulk_modulus + 4.0 * m.shear_modulus / 3.0) / density);
}

}  // namespace sph
