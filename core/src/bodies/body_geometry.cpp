#include "sph/bodies/body_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph {

BodyGeometry BodyGeometry::from(const BodyParams& p) {
  BodyGeometry g;
  g.shape = p.shape;
  g.radius = 0.5 * p.diameter_m;
  g.height = p.height_m;
  g.pads.clear();
  for (const auto& o : p.pad_offsets_m) g.pads.push_back(Vec3<double>{o[0], o[1], 0.0});
  if (g.pads.empty()) g.pads.push_back(Vec3<double>{});
  return g;
}

double BodyGeometry::depth(Vec3<double> p) const {
  double d = -std::numeric_limits<double>::infinity();
  for (const Vec3<double>& pad : pads) d = std::max(d, pad_depth(p - pad));
  return d;
}

double BodyGeometry::pad_depth(Vec3<double> p) const {
  const double r = std::sqrt(p.x * p.x + p.y * p.y);
  if (shape == BodyShape::cylinder) return std::min({radius - r, p.z, height - p.z});
  // Hemisphere-nosed: sphere of radius R centred on the axis at z = R below, cylinder above.
  if (p.z >= radius) return std::min(radius - r, height - p.z);
  const double dz = p.z - radius;
  return std::min(radius - std::sqrt(r * r + dz * dz), height - p.z);
}

double BodyGeometry::volume() const {
  const double pi = 3.14159265358979323846;
  const double n = static_cast<double>(pads.size());
  if (shape == BodyShape::cylinder) return n * pi * radius * radius * height;
  return n * (pi * radius * radius * (height - radius) + 2.0 / 3.0 * pi * radius * radius * radius);
}

namespace {

/// One pad on the frame's axis.
MassProperties pad_mass_properties(const BodyGeometry& g, double mass) {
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

}  // namespace

MassProperties mass_properties(const BodyGeometry& g, double mass) {
  // Each pad has mass / n and the inertia of a pad on its own axis; the pads' axes are parallel
  // and their centres of mass at the same height, so the parallel-axis shifts are horizontal.
  // (One pad on the axis: exactly the pad's properties.)
  BodyGeometry one = g;
  one.pads = {Vec3<double>{}};
  const double n = static_cast<double>(g.pads.size());
  const MassProperties pad = pad_mass_properties(one, mass / n);
  Vec3<double> centre{};
  for (const Vec3<double>& p : g.pads) centre += p;
  centre = (1.0 / n) * centre;
  MassProperties mp;
  mp.centre_of_mass = pad.centre_of_mass + centre;
  Vec3<double> inertia{};
  double product = 0;
  for (const Vec3<double>& p : g.pads) {
    const double dx = p.x - centre.x, dy = p.y - centre.y;
    inertia += pad.principal_inertia + (mass / n) * Vec3<double>{dy * dy, dx * dx, dx * dx + dy * dy};
    product += (mass / n) * dx * dy;
  }
  mp.principal_inertia = inertia;
  mp.product_xy = product;
  return mp;
}

namespace {

/// The lowest point of the pad on the frame's axis, for the centre of mass at com_body of that frame.
double pad_lowest_point_z(const BodyGeometry& g, const Vec3<double>& com_world, const Quaternion<double>& q,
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

}  // namespace

double lowest_point_z(const BodyGeometry& g, const Vec3<double>& com_world, const Quaternion<double>& q,
                      const Vec3<double>& com_body) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vec3<double>& pad : g.pads) lowest = std::min(lowest, pad_lowest_point_z(g, com_world, q, com_body - pad));
  return lowest;
}

}  // namespace sph
