#pragma once
#include <cstdint>

namespace sph {

/// What a particle is. Stored as a byte per particle; the numeric values are written to
/// snapshot files ("kind" dataset) and documented in docs/OUTPUTS.md.
enum class ParticleKind : std::uint8_t {
  soil = 0,  ///< moves, evolves density and stress
  wall = 1,  ///< fixed container particle (floor and sides); evolves density and stress, never moves
  body = 2,  ///< rigidly attached to a body; velocity from the body's motion (Eq. 29)
};

}  // namespace sph
