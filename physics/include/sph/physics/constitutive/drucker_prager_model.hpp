#pragma once
// The Drucker-Prager model (drucker_prager.hpp) behind the constitutive interface both engines
// call (issue 15, item 1). A constitutive model is a type with
//   Parameters<T>                       its parameters in number type T (host and device);
//   update(stress, L, dt, parameters)   the stress over one step for a velocity gradient L,
//                                       with the plastic strain increment and plastic work
//                                       density (StressUpdate<T>);
//   admissible(stress, parameters)      the stress returned to the admissible set (initial state);
//   elastic_energy_density(stress, p)   the energy the elastic part stores (J/m^3);
//   wave_speed(parameters, density)     the P-wave speed c_s of the CFL limit and the viscosity.
// A second model is one header like this one, a value of ConstitutiveModel (formulation.hpp)
// and a case of with_constitutive_model.
#include "sph/physics/config.hpp"
#include "sph/physics/drucker_prager.hpp"
#include "sph/physics/material.hpp"

namespace sph {

struct DruckerPragerModel {
  static constexpr const char* name = "drucker_prager";

  template <class T>
  using Parameters = DruckerPragerMaterial<T>;

  template <class T>
  SPH_HD static StressUpdate<T> update(const Sym3<T>& stress, const Mat3<T>& velocity_gradient, T dt,
                                       const Parameters<T>& m) {
    return drucker_prager_update(stress, velocity_gradient, dt, m);
  }

  template <class T>
  SPH_HD static Sym3<T> admissible(const Sym3<T>& stress, const Parameters<T>& m) {
    return return_to_yield_surface(stress, m);
  }

  template <class T>
  SPH_HD static T elastic_energy(const Sym3<T>& stress, const Parameters<T>& m) {
    return elastic_energy_density(stress, m);
  }

  /// c_s = sqrt((K + 4G/3) / rho): the moduli are constant, so at the bed's density rho0 it is
  /// the one wave speed of a run (SPEC 1; issue 15, item 7).
  template <class T>
  SPH_HD static T wave_speed(const Parameters<T>& m, T density) {
    return math::sqrt((m.bulk_modulus + T(4) * m.shear_modulus / T(3)) / density);
  }
};

}  // namespace sph
