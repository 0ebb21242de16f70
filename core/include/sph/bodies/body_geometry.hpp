#pragma once
// Geometry of rigid bodies in their own frame: the axis is +z, the origin is the lowest
// point on the axis (centre of the flat bottom for a cylinder, tip of the nose for a
// hemisphere-nosed body). Used for particle placement, mass properties and the
// penetration depth (lowest point of the body in the world).
//
// A body is one or more identical pads (BodyParams::pad_offsets_m): the pad of `shape`,
// `radius` and `height` on each axis (pad.x, pad.y) of the frame, rigidly joined; one pad at
// (0, 0) is the single footpad or impactor. The scene loader keeps pads apart and requires the
// body axes to be principal axes of the pad group (no product of inertia).
#include <vector>

#include "sph/physics/rigid_body.hpp"
#include "sph/physics/tensor.hpp"
#include "sph/scene/scene.hpp"

namespace sph {

struct BodyGeometry {
  BodyShape shape = BodyShape::cylinder;
  double radius = 0;  ///< m, of each pad
  double height = 0;  ///< total height along the axis, m, of each pad
  std::vector<Vec3<double>> pads = {Vec3<double>{}};  ///< the pads' axes (x, y, 0) in the frame

  static BodyGeometry from(const BodyParams& p);

  /// Depth of a point below the surface (> 0 inside, <= 0 outside), in the body frame.
  double depth(Vec3<double> p) const;
  bool inside(Vec3<double> p) const { return depth(p) > 0.0; }
  double volume() const;
  /// Depth below the surface of the pad on the frame's axis.
  double pad_depth(Vec3<double> p) const;
};

/// Mass properties of a body of uniform density with the given total mass.
struct MassProperties {
  Vec3<double> centre_of_mass;  ///< in the body frame (origin at the lowest axis point)
  Vec3<double> principal_inertia;  ///< about the centre of mass, body axes (kg m^2)
  double product_xy = 0;        ///< I_xy about the centre of mass (0 when the body axes are principal)
};
/// One pad integrated on a grid, the pads combined by the parallel-axis theorem.
MassProperties mass_properties(const BodyGeometry& g, double mass);

/// Lowest world z of the body, given its centre of mass R0, orientation q, and the
/// centre of mass in the body frame.
double lowest_point_z(const BodyGeometry& g, const Vec3<double>& centre_of_mass_world,
                      const Quaternion<double>& orientation, const Vec3<double>& centre_of_mass_body);

}  // namespace sph
