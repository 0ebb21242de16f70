#pragma once
// What every boundary treatment shares: which pairs act, where a boundary particle's stress
// comes from, and the parameters a treatment may need (boundary/*.hpp; formulation.hpp).
//
// A boundary treatment is a type with these static members (both engines' loops call them;
// see ARCHITECTURE.md, "Add a boundary treatment"):
//   name                            its scene value (numerics.boundary_treatment)
//   in_strain_rate(i, side_of_j)    j enters i's velocity gradient and density rate (pass A)
//   in_momentum(i, side_of_j)       j acts on i in the momentum equation (pass B); side_of_j()
//                                   gives j's PairSide, loaded only when the treatment calls it
//   present(i, i_point, j, j_point) what the pair's two sides present to the momentum pair term
//                                   (MomentumPoint, changed in place); it must treat (i, j) and
//                                   (j, i) alike, so that m_i a_ij = -m_j a_ji still holds
//   stress_source(i)                where i's stress comes from (BoundaryStress below)
//   extra_acceleration(i, j, x_ij, r, m_i, m_j, prm)  a pair term of its own on i, an acceleration
//                                   (m/s^2), with m_i a_ij = -m_j a_ji (SoilBoundaryPairs: the
//                                   repulsive layer, repulsive_layer.hpp, when the scene sets it)
// Everything here is host and device code; none of it may allocate or branch on run-time data
// other than its arguments.
#include "sph/physics/boundary/pair_side.hpp"
#include "sph/physics/boundary/repulsive_layer.hpp"
#include "sph/physics/pair_terms.hpp"
#include "sph/physics/config.hpp"
#include "sph/physics/tensor.hpp"

namespace sph {

/// Where a particle's stress comes from. Soil particles are always `constitutive`.
enum class BoundaryStress : unsigned char {
  constitutive,       ///< integrated by the constitutive model from its own velocity gradient (pass A)
  equation_of_state,  ///< -p(rho) I from its density (dynamic_pressure.hpp), in pass A
  extrapolated,       ///< from the soil neighbours after pass A (adami.hpp): the engines' extra pass
  presented_by_soil,  ///< none of its own: each pair presents the soil particle's (mirror.hpp)
};

/// Run constants a treatment may read (both engines fill them the same way from the scene).
template <class T>
struct BoundaryParameters {
  T reference_density;  ///< rho0 of the soil (kg/m^3)
  T eos_stiffness;      ///< c0^2 of p = c0^2 (rho - rho0) (m^2/s^2): c_p^2 (dynamic_pressure.hpp)
  Vec3<T> gravity;      ///< (0, 0, -g) (m/s^2)
};

/// The pair rules every treatment here shares: a soil particle sees every neighbour; the internal
/// forces of a rigid body cancel (a body particle ignores its own body's particles); wall-wall
/// pairs move nothing. Every neighbour enters the velocity gradient: the velocity gradient of a
/// particle next to a wall sees the wall at rest.
struct SoilBoundaryPairs {
  template <class SideOfJ>
  SPH_HD static constexpr bool in_strain_rate(PairSide, SideOfJ&&) { return true; }

  template <class SideOfJ>
  SPH_HD static bool in_momentum(PairSide i, SideOfJ&& side_of_j) {
    if (i.is(ParticleKind::soil)) return true;
    const PairSide j = side_of_j();
    if (i.is(ParticleKind::body)) return !(j.is(ParticleKind::body) && j.body == i.body);
    return !(i.is(ParticleKind::wall) && j.is(ParticleKind::wall));
  }

  /// Each side presents its own state (every treatment but mirror.hpp).
  template <class T>
  SPH_HD static void present(PairSide, MomentumPoint<T>&, PairSide, MomentumPoint<T>&) {}

  /// The repulsive layer when the scene asks for it (repulsive_layer.hpp), on every treatment.
  template <class T, class Prm>
  SPH_HD static Vec3<T> extra_acceleration(PairSide i, PairSide j, const Vec3<T>& x_ij, T r, T m_i, T m_j,
                                           const Prm& prm) {
    return repulsive_acceleration(i, j, x_ij, r, m_i, m_j, prm.repulsion_strength, prm.repulsion_range);
  }
};

/// Where the treatment's wall and body particles get their stress.
template <class Boundary>
SPH_HD constexpr BoundaryStress boundary_stress_source() {
  return Boundary::stress_source(PairSide{static_cast<std::uint8_t>(ParticleKind::wall), -1});
}

/// True if the treatment's boundary stress comes from the engines' extrapolation pass.
template <class Boundary>
SPH_HD constexpr bool extrapolates_stress() {
  return boundary_stress_source<Boundary>() == BoundaryStress::extrapolated;
}

/// True if the treatment's boundary particles have a stress from the equation of state.
template <class Boundary>
SPH_HD constexpr bool boundary_stress_from_density() {
  return boundary_stress_source<Boundary>() == BoundaryStress::equation_of_state;
}

/// True if the treatment's boundary particles hold a material stress whose elastic energy counts
/// (the constitutive points'); soil particles always do.
template <class Boundary>
SPH_HD constexpr bool boundary_stores_elastic_energy() {
  return boundary_stress_source<Boundary>() == BoundaryStress::constitutive;
}

/// True for a soil-boundary pair (either order).
SPH_HD constexpr bool soil_boundary_pair(PairSide i, PairSide j) {
  return i.is(ParticleKind::soil) != j.is(ParticleKind::soil);
}

}  // namespace sph
