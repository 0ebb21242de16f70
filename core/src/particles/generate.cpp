// Initial particle placement. Every particle stands for a cube of side dp:
//  - soil: centres ((i + 1/2) dp, (j + 1/2) dp, (k + 1/2) dp) filling the bed
//    [0, Lx] x [0, Ly] x [0, Lz]; the bed surface is z = Lz;
//  - walls: the same lattice continued for `wall_layers` layers below the floor and
//    beside the four sides, up to the bed surface (the top is free);
//  - bodies: a lattice of spacing dp in the body frame, centred on the axis (on each pad's
//    axis for a body of several pads), keeping the points within `particle_layers` dp of the
//    body surface (a shell thick enough to fill the kernel support; the interior never meets
//    soil).
// With symmetry planes (domain.symmetry, sph/physics/symmetry.hpp) only the part beyond them is
// generated: the bed lattice starts at the plane x = Lx/2 (and y = Ly/2) with round(L / (2 dp))
// cells on that side, no wall on the plane, and each body keeps its lattice points beyond the
// planes (the body is centred on them, so its lattice has none on a plane).
#include "sph/particles/generate.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sph/bodies/body_geometry.hpp"

namespace sph {

namespace {

struct Lattice {
  long nx, ny, nz;  // soil cells per axis
  long layers;      // wall layers
  double dp;
  double x_origin = 0, y_origin = 0;  // the low edge of the generated bed (a plane, with symmetry)
  bool x_plane = false, y_plane = false;  // a mirror plane at the low edge: no wall there
  double at(long i) const { return (static_cast<double>(i) + 0.5) * dp; }  // cell-centre coordinate
  long wall_low_x() const { return x_plane ? 0 : -layers; }
  long wall_low_y() const { return y_plane ? 0 : -layers; }
  double count() const {
    return static_cast<double>(nx + (x_plane ? 1 : 2) * layers) * static_cast<double>(ny + (y_plane ? 1 : 2) * layers) *
           static_cast<double>(nz + layers);
  }
};

Lattice bed_lattice(const Scene& s) {
  const double dp = s.numerics.particle_spacing_m;
  const MirrorPlanes<double> planes = mirror_planes(s);
  auto cells = [dp](double length) { return static_cast<long>(std::floor(length / dp + 0.5)); };
  const std::array<double, 3>& bed = s.domain.bed_size_m;
  Lattice l{cells(planes.x ? 0.5 * bed[0] : bed[0]), cells(planes.y ? 0.5 * bed[1] : bed[1]), cells(bed[2]),
            static_cast<long>(s.resolved_wall_layers()), dp};
  l.x_plane = planes.x;
  l.y_plane = planes.y;
  l.x_origin = planes.x ? planes.x0 : 0.0;
  l.y_origin = planes.y ? planes.y0 : 0.0;
  return l;
}

/// Calls f(x, y, z, kind) for each soil and wall particle, soil first.
template <class F>
void for_each_bed_particle(const Lattice& l, F&& f) {
  for (long k = 0; k < l.nz; ++k)
    for (long j = 0; j < l.ny; ++j)
      for (long i = 0; i < l.nx; ++i)
        f(l.x_origin + l.at(i), l.y_origin + l.at(j), l.at(k), ParticleKind::soil);
  for (long k = -l.layers; k < l.nz; ++k)
    for (long j = l.wall_low_y(); j < l.ny + l.layers; ++j)
      for (long i = l.wall_low_x(); i < l.nx + l.layers; ++i) {
        const bool inside = k >= 0 && i >= 0 && i < l.nx && j >= 0 && j < l.ny;
        if (!inside) f(l.x_origin + l.at(i), l.y_origin + l.at(j), l.at(k), ParticleKind::wall);
      }
}

/// Calls f(p_body_frame) for each particle of a body (origin at the lowest axis point); with
/// symmetry planes (through the axis: validation) only those beyond them.
template <class F>
void for_each_body_particle(const Scene& s, const BodyParams& b, F&& f) {
  const MirrorPlanes<double> planes = mirror_planes(s);
  const double dp = s.numerics.particle_spacing_m;
  const BodyGeometry g = BodyGeometry::from(b);
  const double shell = s.resolved_body_layers(b) * dp;
  const long nr = static_cast<long>(std::ceil(g.radius / dp));
  const long nz = static_cast<long>(std::ceil(g.height / dp));
  // A lattice centred on each pad's axis (pads do not overlap: each point belongs to one).
  for (const Vec3<double>& pad : g.pads)
    for (long k = 0; k < nz; ++k)
      for (long j = -nr; j < nr; ++j)
        for (long i = -nr; i < nr; ++i) {
          const Vec3<double> p = pad + Vec3<double>{(static_cast<double>(i) + 0.5) * dp,
                                                    (static_cast<double>(j) + 0.5) * dp,
                                                    (static_cast<double>(k) + 0.5) * dp};
          const double d = g.depth(p);
          const bool beyond_planes = (!planes.x || p.x > 0.0) && (!planes.y || p.y > 0.0);
          if (d > 0.0 && d <= shell && beyond_planes) f(p);
        }
}

}  // namespace

double particle_count_bound(const Scene& scene) {
  const double dp = scene.numerics.particle_spacing_m;
  const std::array<double, 3>& bed = scene.domain.bed_size_m;
  auto cells = [dp](double length) { return std::floor(length / dp + 0.5); };
  const double layers = scene.resolved_wall_layers();
  const MirrorPlanes<double> planes = mirror_planes(scene);
  // With symmetry: the generated part, one wall fewer per plane.
  const double across_x = planes.x ? cells(0.5 * bed[0]) + layers : cells(bed[0]) + 2 * layers;
  const double across_y = planes.y ? cells(0.5 * bed[1]) + layers : cells(bed[1]) + 2 * layers;
  double count = across_x * across_y * (cells(bed[2]) + layers);
  for (const BodyParams& b : scene.bodies) {
    const BodyGeometry g = BodyGeometry::from(b);
    const double across = 2 * std::ceil(g.radius / dp);
    count += static_cast<double>(g.pads.size()) * across * across * std::ceil(g.height / dp);
  }
  return count;
}

ParticleCounts count_particles(const Scene& scene) {
  const double bound = particle_count_bound(scene);
  if (!(bound <= kMaxParticleCount))
    throw std::overflow_error("count_particles: the scene '" + scene.name + "' needs about " + std::to_string(bound) +
                              " particles, more than " + std::to_string(static_cast<long long>(kMaxParticleCount)));
  ParticleCounts c;
  const Lattice l = bed_lattice(scene);
  c.soil = static_cast<std::size_t>(l.nx * l.ny * l.nz);
  c.wall = static_cast<std::size_t>(l.count()) - c.soil;
  for (const auto& b : scene.bodies) {
    std::size_t n = 0;
    for_each_body_particle(scene, b, [&n](const Vec3<double>&) { ++n; });
    c.per_body.push_back(n);
    c.body += n;
  }
  return c;
}

ParticleSet generate_particles(const Scene& scene) {
  const ParticleCounts counts = count_particles(scene);
  const Lattice l = bed_lattice(scene);
  const double rho0 = scene.material.density_kg_m3;
  const double mass = rho0 * l.dp * l.dp * l.dp;
  const double g = scene.numerics.gravity_m_s2;
  const double z_surface = static_cast<double>(l.nz) * l.dp;
  const double k0 = resolved_k0(scene);
  const BoundaryParameters<double> boundary = boundary_parameters(scene);
  const bool eos_boundary = with_boundary_treatment(
      scene.numerics.boundary_treatment, [](auto b) { return boundary_stress_from_density<decltype(b)>(); });

  ParticleSet p;
  p.reserve(counts.total());
  for_each_bed_particle(l, [&](double x, double y, double z, ParticleKind kind) {
    p.push(x, y, z, mass, rho0, kind);
    // Geostatic stress (SPEC 1): sigma_zz = -rho0 g (z_surface - z), sigma_xx = sigma_yy = K0 sigma_zz;
    // none with initial_state.stress: zero (the bed settles under gravity).
    const double szz = scene.initial_state.stress == InitialStress::zero ? 0.0 : -rho0 * g * (z_surface - z);
    p.szz.back() = szz;
    p.sxx.back() = k0 * szz;
    p.syy.back() = k0 * szz;
    // A boundary whose stress is -p(rho) I (boundary/dynamic_pressure.hpp) starts at the
    // pressure of that stress, -tr(sigma)/3, through its density.
    if (kind != ParticleKind::soil && eos_boundary) {
      const double pressure = -(1.0 + 2.0 * k0) * szz / 3.0;
      p.density.back() = boundary_density_at_pressure(pressure, boundary);
      p.sxx.back() = p.syy.back() = p.szz.back() = -boundary_pressure(p.density.back(), boundary);
    }
  });
  for (std::size_t bi = 0; bi < scene.bodies.size(); ++bi) {
    const BodyParams& b = scene.bodies[bi];
    const BodyGeometry geom = BodyGeometry::from(b);
    const MassProperties mp = mass_properties(geom, b.mass_kg);
    // World position of the body-frame origin (lowest axis point) at t = 0.
    const Vec3<double> origin{b.position_xy_m[0], b.position_xy_m[1], z_surface + b.initial_gap_m};
    const Vec3<double> v{b.velocity_m_s[0], b.velocity_m_s[1], b.velocity_m_s[2]};
    for_each_body_particle(scene, b, [&](const Vec3<double>& q) {
      const Vec3<double> w = origin + q;
      p.push(w.x, w.y, w.z, mass, rho0, ParticleKind::body, static_cast<std::int32_t>(bi));
      const Vec3<double> r = q - mp.centre_of_mass;
      p.body_rx.back() = r.x;
      p.body_ry.back() = r.y;
      p.body_rz.back() = r.z;
      p.vx.back() = v.x;
      p.vy.back() = v.y;
      p.vz.back() = v.z;
    });
  }
  if (p.size() != counts.total()) throw std::logic_error("generate_particles: count mismatch");
  return p;
}

}  // namespace sph
