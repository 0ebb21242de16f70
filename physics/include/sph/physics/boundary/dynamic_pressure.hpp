#pragma once
// Boundary treatment "dynamic_pressure": DualSPHysics' dynamic boundary particles (Crespo,
// Gomez-Gesteira & Dalrymple 2007, CMC 5; DualSPHysics, Dominguez et al. 2022): a wall or body
// particle evolves its density by the continuity equation (15) like the soil's and presents a
// pressure only, from an equation of state, sigma_w = -p I with
//   p = c0^2 (rho - rho0),   rho kept >= rho0 (so p >= 0: a boundary pushes, never pulls),
// c0 the soil's P-wave speed c_p (constitutive model's wave_speed at rho0: c0^2 rho0 = K + 4G/3,
// the confined modulus, so a boundary particle is as stiff in compression as the soil under
// uniaxial strain; DualSPHysics takes the run's numerical sound speed, which here is c_p). No deviatoric stress, no stress memory beyond its density.
#include "sph/physics/boundary/boundary_rules.hpp"
#include "sph/physics/pair_terms.hpp"

namespace sph {

/// The equation of state's pressure (Pa) at density rho (already kept >= rho0).
template <class T>
SPH_HD T boundary_pressure(T density, const BoundaryParameters<T>& prm) {
  const T p = prm.eos_stiffness * (density - prm.reference_density);
  return p > T(0) ? p : T(0);
}

/// The density at which the equation of state gives pressure p >= 0 (the initial state: a
/// boundary particle starts at the pressure of its initial stress, -tr(sigma)/3, as DualSPHysics
/// starts its boundaries hydrostatic).
template <class T>
SPH_HD T boundary_density_at_pressure(T pressure, const BoundaryParameters<T>& prm) {
  return prm.reference_density + (pressure > T(0) ? pressure : T(0)) / prm.eos_stiffness;
}

struct DynamicPressureBoundary : SoilBoundaryPairs {
  static constexpr const char* name = "dynamic_pressure";

  SPH_HD static constexpr BoundaryStress stress_source(PairSide i) {
    return i.is(ParticleKind::soil) ? BoundaryStress::constitutive : BoundaryStress::equation_of_state;
  }
};

}  // namespace sph
