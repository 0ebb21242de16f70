#pragma once
// When a decomposed run's ghosts are refreshed: before which neighbour pass (both engines'
// domains; each engine lists the fields its pass reads of a neighbour).
namespace sph {

enum class HaloStage {
  velocity_gradient,  ///< before pass A: position, velocity, density
  momentum,           ///< before pass B: position, velocity, density, stress, artificial stress
};

}  // namespace sph
