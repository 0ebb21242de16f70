#pragma once
// What a boundary treatment knows of each particle of a pair: its kind and its body.
#include <cstdint>

#include "sph/physics/config.hpp"
#include "sph/physics/particle_kind.hpp"

namespace sph {

struct PairSide {
  std::uint8_t kind;  ///< ParticleKind as stored
  std::int32_t body;  ///< body index of a body particle, -1 otherwise

  SPH_HD constexpr bool is(ParticleKind k) const { return kind == static_cast<std::uint8_t>(k); }
};

}  // namespace sph
