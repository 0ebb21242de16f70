#pragma once
// Boundary treatment "adami": a wall or body particle's stress is extrapolated each step from
// its soil neighbours, with no memory of its own (Adami, Hu & Adams 2012, J. Comput. Phys. 231,
// Eq. 27, for the pressure; the soil form of Chrono's CRM, Hu et al. 2019/2023, and LOQUAT,
// Yang et al. 2021: the whole stress tensor Shepard-averaged, the wall-acceleration term on
// its isotropic part):
//   sigma_w = [ sum_s sigma_s W_ws + ( (g - a_w) . sum_s rho_s (x_s - x_w) W_ws ) I ] / sum_s W_ws,
// g = (0, 0, -g) and a_w the boundary particle's acceleration (0 for a wall, the body's linear
// acceleration F/M + g for a moving body: the rotational part is left out). A boundary particle
// with no soil neighbour has zero stress. The engines compute it in a pass of its own between
// the stress update and the momentum pass; its artificial stress follows from it as the soil's
// does. Density and velocity are the boundary's own (continuity; the wall's or body's motion).
#include "sph/physics/artificial_terms.hpp"
#include "sph/physics/boundary/boundary_rules.hpp"
#include "sph/physics/pair_terms.hpp"

namespace sph {

/// The sums of one boundary particle's extrapolation.
template <class T>
struct ExtrapolationSums {
  Sym3<T> weighted_stress{};         ///< sum sigma_s W
  Vec3<T> weighted_density_offset{}; ///< sum rho_s (x_s - x_w) W
  T weight = T(0);                   ///< sum W
};

/// Adds soil neighbour s (stress, density, x_s - x_w, kernel value) to the sums.
template <class T>
SPH_HD void accumulate_extrapolation(ExtrapolationSums<T>& sums, const Sym3<T>& stress, T density,
                                     const Vec3<T>& soil_minus_wall, T w) {
  sums.weighted_stress = sums.weighted_stress + w * stress;
  sums.weighted_density_offset += (density * w) * soil_minus_wall;
  sums.weight += w;
}

/// sigma_w from the sums; g_minus_a = g - a_w.
template <class T>
SPH_HD Sym3<T> extrapolated_stress(const ExtrapolationSums<T>& sums, const Vec3<T>& g_minus_a) {
  if (!(sums.weight > T(0))) return Sym3<T>{};
  const T inv = T(1) / sums.weight;
  return inv * (sums.weighted_stress + Sym3<T>::identity(dot(g_minus_a, sums.weighted_density_offset)));
}

struct AdamiBoundary : SoilBoundaryPairs {
  static constexpr const char* name = "adami";

  SPH_HD static constexpr BoundaryStress stress_source(PairSide i) {
    return i.is(ParticleKind::soil) ? BoundaryStress::constitutive : BoundaryStress::extrapolated;
  }
};

}  // namespace sph
