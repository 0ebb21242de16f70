#pragma once
// Host-side, read-only view of the particle fields that a snapshot writes. Engines fill it
// from their own storage (the GPU engine copies to host first). All arrays have `count`
// entries; vector fields are separate x/y/z arrays; stress is six arrays in the Sym3 order
// (xx, yy, zz, xy, yz, xz).
#include <cstddef>
#include <cstdint>

namespace sph {

struct SnapshotView {
  double time_s = 0;
  std::int64_t step = 0;
  std::size_t count = 0;
  const double* position[3] = {nullptr, nullptr, nullptr};
  const double* velocity[3] = {nullptr, nullptr, nullptr};
  const double* density = nullptr;
  const double* stress[6] = {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
  const double* plastic_strain = nullptr;   ///< accumulated equivalent plastic strain
  const std::uint8_t* kind = nullptr;       ///< ParticleKind
  const std::int32_t* body_id = nullptr;    ///< body index, -1 for soil and walls
  const std::int64_t* particle_id = nullptr;///< stable id (index at generation)
};

}  // namespace sph
