#pragma once
// Host structure-of-arrays particle storage in double precision, owned by RAII vectors.
// This is the generation output and the CPU engine's state; the GPU engine copies it to
// device buffers of its own.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/io/snapshot_view.hpp"
#include "sph/particles/particle_kind.hpp"

namespace sph {

struct ParticleSet {
  std::vector<double> x, y, z;           ///< position (m)
  std::vector<double> vx, vy, vz;        ///< velocity (m/s)
  std::vector<double> mass;              ///< SPH mass m = rho0 dp^3 (kg)
  std::vector<double> density;           ///< rho (kg/m^3)
  std::vector<double> sxx, syy, szz, sxy, syz, sxz;  ///< Cauchy stress (Pa), tension positive
  std::vector<double> plastic_strain;    ///< accumulated equivalent plastic strain
  std::vector<std::uint8_t> kind;        ///< ParticleKind
  std::vector<std::int32_t> body_id;     ///< -1 unless kind == body
  std::vector<std::int64_t> id;          ///< index at generation (stable across reordering)
  // Body particles: position in the body frame relative to the centre of mass (m).
  std::vector<double> body_rx, body_ry, body_rz;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  void reserve(std::size_t n);
  /// Appends one particle with zero velocity, stress and plastic strain.
  void push(double px, double py, double pz, double m, double rho, ParticleKind k, std::int32_t body = -1);
  SnapshotView view(double time_s, std::int64_t step) const;
};

}  // namespace sph
