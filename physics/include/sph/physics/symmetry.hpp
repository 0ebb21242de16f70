#pragma once
// Mirror symmetry planes (scene domain.symmetry, issue 16 item 1), written once for both
// engines (host and device).
//
// A plane x = x0 (or y = y0) through the bed centre stands for the half of the domain beyond it:
// every particle within the neighbour-search radius of a plane has a ghost, its mirror image
// (a read-only copy that the neighbour passes read and nothing integrates), with
//   position  x' = 2 x0 - x            (the other coordinates kept)
//   velocity, acceleration, body-frame offset: the component normal to the plane negated
//   stress and artificial stress: sigma' = M sigma M, M = diag(-1, 1, 1) for the x plane,
//     so sigma'_xy = -sigma_xy, sigma'_xz = -sigma_xz and the rest kept (diag(1, -1, 1) and
//     xy, yz for the y plane);
//   scalars (mass, density, plastic strain, kind, body) kept.
// With both planes (quarter) a particle near both has three ghosts: across x, across y and across
// both (the corner image, both reflections). A soil particle that crosses a plane is replaced by
// its mirror image, which is the same physical state of the whole symmetric domain.
//
// What the real particles compute is their share of the whole body: a field symmetric about the
// planes gives the whole domain's sums as (whole_domain_vector): the components normal to a plane
// cancel, the others double per plane; axial vectors (torques, angular momenta) the reverse.
#include <cstdint>

#include "sph/physics/tensor.hpp"

namespace sph {

/// Which planes a ghost is reflected across: bit 0 the x plane, bit 1 the y plane.
using MirrorMask = std::uint8_t;
constexpr MirrorMask kMirrorX = 1, kMirrorY = 2, kMirrorXY = 3;

template <class Real>
struct MirrorPlanes {
  bool x = false, y = false;  ///< planes present
  Real x0 = 0, y0 = 0;        ///< their positions (m)

  SPH_HD int count() const { return (x ? 1 : 0) + (y ? 1 : 0); }
  /// The whole domain's size over the computed part's: 1, 2 or 4.
  SPH_HD Real domain_factor() const { return Real(1 << count()); }
};

/// Position reflected across the planes of `mask`.
template <class Real>
SPH_HD Vec3<Real> mirror_point(const Vec3<Real>& p, MirrorMask mask, const MirrorPlanes<Real>& planes) {
  return {(mask & kMirrorX) ? Real(2) * planes.x0 - p.x : p.x, (mask & kMirrorY) ? Real(2) * planes.y0 - p.y : p.y, p.z};
}

/// A polar vector (velocity, acceleration, offset) reflected across the planes of `mask`.
template <class Real>
SPH_HD Vec3<Real> mirror_vector(const Vec3<Real>& v, MirrorMask mask) {
  return {(mask & kMirrorX) ? -v.x : v.x, (mask & kMirrorY) ? -v.y : v.y, v.z};
}

/// M sigma M for the planes of `mask` (M = diag(+-1, +-1, 1)).
template <class Real>
SPH_HD Sym3<Real> mirror_tensor(const Sym3<Real>& s, MirrorMask mask) {
  const Real sx = (mask & kMirrorX) ? Real(-1) : Real(1), sy = (mask & kMirrorY) ? Real(-1) : Real(1);
  return {s.xx, s.yy, s.zz, sx * sy * s.xy, sy * s.yz, sx * s.xz};
}

/// The sign component i (0 x, 1 y, 2 z; -1 for none) of a vector, or component (i, j) of a
/// tensor, takes under the reflection of `mask`.
SPH_HD int mirror_axis_sign(int axis, MirrorMask mask) {
  return (axis == 0 && (mask & kMirrorX)) || (axis == 1 && (mask & kMirrorY)) ? -1 : 1;
}
SPH_HD int mirror_sign(int i, int j, MirrorMask mask) {
  return (i < 0 ? 1 : mirror_axis_sign(i, mask)) * (j < 0 ? 1 : mirror_axis_sign(j, mask));
}

/// The whole domain's sum of a polar vector field whose computed part sums to `part`.
template <class Real>
SPH_HD Vec3<Real> whole_domain_vector(const Vec3<Real>& part, const MirrorPlanes<Real>& planes) {
  const Real f = planes.domain_factor();
  return {planes.x ? Real(0) : f * part.x, planes.y ? Real(0) : f * part.y, f * part.z};
}

/// The same for an axial vector (torque, angular momentum): its component normal to a plane
/// adds up, the components along it cancel.
template <class Real>
SPH_HD Vec3<Real> whole_domain_axial(const Vec3<Real>& part, const MirrorPlanes<Real>& planes) {
  const Real f = planes.domain_factor();
  const bool keep_x = !planes.y, keep_y = !planes.x, keep_z = !planes.x && !planes.y;
  return {keep_x ? f * part.x : Real(0), keep_y ? f * part.y : Real(0), keep_z ? f * part.z : Real(0)};
}

}  // namespace sph
