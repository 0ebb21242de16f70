#include "sph/bodies/body_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

double BodyGeometry::depth(Vec3<double> p) const {
  const double r = std::sqrt(p.x * p.x + p.y * p.y);
  if (shape == BodyShape::cylinder) return std::min({radius - r, p.z, height - p.z});
  // Hemisphere-nosed: sphere of radius R centred on the axis at z = R below, cylinder above.
  if (p.z >= radius) return std::min(radius - r, height - p.z);
  const double dz = p.z - radius;
  return std::min(radius - std::sqrt(r * r + dz * dz), height - p.z);
}

double BodyGeometry::volume() const {
  const double pi = 3.14159265358979323846;
  if (shape == BodyShape::cylinder) return pi * radius * radius * height;
  return pi * radius * radius * (height - radius) + 2.0 / 3.0 * pi * radius * radius * radius;
}

MassProperties mass_properties(const BodyGeometry& g, double mass) {
  // Midpoint-rule integration over a fine grid of the bounding box (uniform density).
  // For a cylinder it reproduces I_zz = M R^2 / 2 and I_xx = M (3R^2 + H^2)/12 to ~1e-4.
  const int n = 160;
  const double dx = 2.0 * g.radius / n, dz = g.height / n;
  double count = 0, sz = 0, sxx = 0, szz = 0, srr = 0;
  for (int k = 0; k < n; ++k) {
    const double z = (k + 0.5) * dz;
    for (int j = 0; j < n; ++j) {
      const double y = -g.radius + (j + 0.5) * dx;
      for (int i = 0; i < n; ++i) {
        const double x = -g.radius + (i + 0.5) * dx;
        if (!g.inside({x, y, z})) continue;
        count += 1;
        sz += z;
        szz += z * z;
        sxx += x * x;
        srr += x * x + y * y;
      }
    }
  }
  MassProperties mp;
  const double zc = sz / count;
  mp.centre_of_mass = {0.0, 0.0, zc};
  const double mean_x2 = sxx / count, mean_r2 = srr / count, var_z = szz / count - zc * zc;
  // I_xx = M <y^2 + (z - zc)^2>, with <y^2> = <x^2> by symmetry.
  mp.principal_inertia = {mass * (mean_x2 + var_z), mass * (mean_x2 + var_z), mass * mean_r2};
  return mp;
}

double lowest_point_z(const BodyGeometry& g, const Vec3<double>& com_world, const Quaternion<double>& q,
                      const Vec3<double>& com_body) {
  const Vec3<double> axis = rotate(q, Vec3<double>{0.0, 0.0, 1.0});
  const double rim = g.radius * std::sqrt(std::max(0.0, 1.0 - axis.z * axis.z));
  const Vec3<double> bottom = com_world + rotate(q, Vec3<double>{0.0, 0.0, 0.0} - com_body);
  const Vec3<double> top = com_world + rotate(q, Vec3<double>{0.0, 0.0, g.height} - com_body);
  const double top_low = top.z - rim;
  if (g.shape == BodyShape::cylinder) return std::min(bottom.z - rim, top_low);
  const Vec3<double> nose_centre = com_world + rotate(q, Vec3<double>{0.0, 0.0, g.radius} - com_body);
  return std::min(nose_centre.z - g.radius, top_low);
}

}  // namespace sph
