#pragma once
// Boundary treatment "constitutive_points" (the paper's, Sec. 2.1, Eqs. 25-31; SPEC 1): wall and body
// particles are SPH particles like the soil's. They carry a density and a stress that evolve
// by the same continuity equation (15) and constitutive update from their own velocity
// gradient (walls at rest, body particles with their body's velocity, Eq. 29), and a soil
// particle sees them through the ordinary pair terms of Eqs. (15), (16), (23) and (24). A
// compressed boundary particle keeps its stress (the stress memory issue 17 asks about).
// The members a treatment has: boundary_rules.hpp.
#include "sph/physics/boundary/boundary_rules.hpp"
#include "sph/physics/pair_terms.hpp"

namespace sph {

struct ConstitutivePoints : SoilBoundaryPairs {
  static constexpr const char* name = "constitutive_points";

  SPH_HD static constexpr BoundaryStress stress_source(PairSide) { return BoundaryStress::constitutive; }
};

}  // namespace sph
