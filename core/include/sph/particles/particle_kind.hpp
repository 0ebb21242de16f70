#pragma once
// ParticleKind lives with the pointwise physics (the boundary treatments read it).
#include "sph/physics/particle_kind.hpp"
