#pragma once
// Boundary treatment "constitutive_points" (the paper's, Sec. 2.1, Eqs. 25-31; SPEC 1): wall and body
// particles are SPH particles like the soil's. They carry a density and a stress that evolve
// by the same continuity equation (15) and constitutive update from their own velocity
// gradient (walls at rest, body particles with their body's velocity, Eq. 29), and a soil
// particle sees them through the ordinary pair terms of Eqs. (15), (16), (23) and (24).
//
// A boundary treatment is a type with these static members (both engines' loops call them;
// see ARCHITECTURE.md, "Add a boundary treatment"):
//   name                            its scene value (numerics.boundary_treatment)
//   in_strain_rate(i, side_of_j)    j enters i's velocity gradient and density rate (pass A)
//   in_momentum(i, side_of_j)       j acts on i in the momentum equation (pass B); side_of_j()
//                                   gives j's PairSide, loaded only when the treatment calls it
//   presented(i, i_point, j_point, j)  the state (MomentumPoint) neighbour j presents to i
//   extra_acceleration(i, j, x_ij, r, m_j)  a pair term of its own on i (e.g. a repulsive
//                                   force), an acceleration (m/s^2)
//   updates_stress(i)               i's stress follows the constitutive update (pass A)
// Everything here is host and device code; none of it may allocate or branch on run-time data
// other than its arguments.
#include "sph/physics/boundary/pair_side.hpp"
#include "sph/physics/pair_terms.hpp"
#include "sph/physics/tensor.hpp"

namespace sph {

struct ConstitutivePoints {
  static constexpr const char* name = "constitutive_points";

  /// Every neighbour: the velocity gradient of a particle next to a wall sees the wall at rest.
  template <class SideOfJ>
  SPH_HD static constexpr bool in_strain_rate(PairSide, SideOfJ&&) { return true; }

  /// Every neighbour, except that the internal forces of a rigid body cancel (a body particle
  /// ignores its own body's particles) and wall-wall pairs move nothing.
  template <class SideOfJ>
  SPH_HD static bool in_momentum(PairSide i, SideOfJ&& side_of_j) {
    if (i.is(ParticleKind::soil)) return true;
    const PairSide j = side_of_j();
    if (i.is(ParticleKind::body)) return !(j.is(ParticleKind::body) && j.body == i.body);
    return !(i.is(ParticleKind::wall) && j.is(ParticleKind::wall));
  }

  /// A wall or body particle presents its own evolved state.
  template <class T>
  SPH_HD static MomentumPoint<T> presented(PairSide, const MomentumPoint<T>& /*i_point*/,
                                           const MomentumPoint<T>& j_point, PairSide) {
    return j_point;
  }

  /// No pair term of its own.
  template <class T>
  SPH_HD static constexpr Vec3<T> extra_acceleration(PairSide, PairSide, const Vec3<T>&, T, T) {
    return Vec3<T>{};
  }

  SPH_HD static constexpr bool updates_stress(PairSide) { return true; }
};

}  // namespace sph
