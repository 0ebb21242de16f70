#pragma once
// Pass A's update of one particle's stress and density under the run's boundary treatment
// (boundary_rules.hpp): the one place both engines ask "where does this stress come from".
#include "sph/physics/boundary/boundary_rules.hpp"
#include "sph/physics/boundary/dynamic_pressure.hpp"
#include "sph/physics/config.hpp"
#include "sph/physics/drucker_prager.hpp"

namespace sph {

/// The stress of particle `side` at the end of the step from its stress at the start, its
/// velocity gradient and the step; `density_new` (from continuity) may be kept >= rho0 here.
/// A stress that is extrapolated after pass A, or presented by the soil, stays as it is.
template <class Boundary, class Model, class T>
SPH_HD StressUpdate<T> particle_stress_update(PairSide side, const Sym3<T>& stress, const Mat3<T>& velocity_gradient,
                                              T dt, const typename Model::template Parameters<T>& material,
                                              const BoundaryParameters<T>& boundary, T& density_new) {
  switch (Boundary::stress_source(side)) {
    case BoundaryStress::constitutive: return Model::update(stress, velocity_gradient, dt, material);
    case BoundaryStress::equation_of_state: {
      if (density_new < boundary.reference_density) density_new = boundary.reference_density;
      StressUpdate<T> u;
      u.stress = Sym3<T>::identity(-boundary_pressure(density_new, boundary));
      return u;
    }
    default: {
      StressUpdate<T> u;
      u.stress = stress;
      return u;
    }
  }
}


}  // namespace sph
