#pragma once
// Boundary treatment "mirror": a wall or body particle has no stress of its own; in each
// soil-boundary pair it presents the soil particle's stress, artificial stress and density
// (sigma_w = sigma_i, rho_w = rho_i), so the pair's stress term is 2 sigma_i / rho_i^2 . gradW,
// the form of SPHinXsys' soil-wall contact (Zhang, Hu et al.: the wall takes the fluid or
// soil particle's own pressure/stress; there a zero-order-consistent wall term). Both sides of
// a pair present the soil particle's state, so the body feels exactly the opposite force. The
// boundary's velocity is its own (the wall or body's: no slip in the velocity gradient and the
// viscosity). Boundary particles away from soil (body-wall pairs) present zero stress.
#include "sph/physics/boundary/boundary_rules.hpp"
#include "sph/physics/pair_terms.hpp"

namespace sph {

struct MirrorBoundary : SoilBoundaryPairs {
  static constexpr const char* name = "mirror";

  template <class T>
  SPH_HD static void present(PairSide i, MomentumPoint<T>& pi, PairSide j, MomentumPoint<T>& pj) {
    if (!soil_boundary_pair(i, j)) {
      if (i.is(ParticleKind::soil)) return;  // soil-soil: their own states
      pi.stress = pj.stress = Sym3<T>{};      // boundary-boundary (a body at a wall): no stress of their own
      pi.artificial_stress = pj.artificial_stress = Sym3<T>{};
      return;
    }
    const MomentumPoint<T>& soil = i.is(ParticleKind::soil) ? pi : pj;
    MomentumPoint<T>& wall = i.is(ParticleKind::soil) ? pj : pi;
    wall.stress = soil.stress;
    wall.artificial_stress = soil.artificial_stress;
    wall.density = soil.density;
  }

  SPH_HD static constexpr BoundaryStress stress_source(PairSide i) {
    return i.is(ParticleKind::soil) ? BoundaryStress::constitutive : BoundaryStress::presented_by_soil;
  }
};

}  // namespace sph
