// Particle generation: counts, lattice, geostatic stress, body shells and mass properties.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/bodies/body_geometry.hpp"
#include "sph/particles/generate.hpp"
#include "test_scenes.hpp"

namespace {

TEST(Generation, CountsMatchGeneratedParticles) {
  const sph::Scene s = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::vertical, {0, 0, -1});
  const sph::ParticleCounts c = sph::count_particles(s);
  const sph::ParticleSet p = sph::generate_particles(s);
  EXPECT_EQ(p.size(), c.total());
  EXPECT_EQ(c.soil, 20u * 20u * 10u);
  // h = 1.7 dp: ceil(3.4) = 4 wall layers below and beside the bed, up to its surface.
  EXPECT_EQ(s.resolved_wall_layers(), 4);
  EXPECT_EQ(c.wall, 28u * 28u * 14u - c.soil);
  std::size_t soil = 0, wall = 0, body = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = static_cast<sph::ParticleKind>(p.kind[i]);
    soil += k == sph::ParticleKind::soil;
    wall += k == sph::ParticleKind::wall;
    body += k == sph::ParticleKind::body;
  }
  EXPECT_EQ(soil, c.soil);
  EXPECT_EQ(wall, c.wall);
  EXPECT_EQ(body, c.body);
}

TEST(Generation, GeostaticStressAndMass) {
  sph::Scene s = sph::test::soil_box(0.05, 0.05, 0.1, 0.005);
  const sph::ParticleSet p = sph::generate_particles(s);
  const double rho = 1202.0, g = 9.81, k0 = 1.0 - std::sin(40.0 * M_PI / 180.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double depth = 0.1 - p.z[i];
    EXPECT_NEAR(p.szz[i], -rho * g * depth, 1e-9);
    EXPECT_NEAR(p.sxx[i], k0 * p.szz[i], 1e-9);
    EXPECT_DOUBLE_EQ(p.mass[i], rho * 0.005 * 0.005 * 0.005);
    EXPECT_EQ(p.sxy[i], 0.0);
  }
}

TEST(Generation, BodyShellIsInsideTheBodyAndThickEnough) {
  const sph::Scene s = sph::test::small_impact(0.004, 0.06, sph::BodyMotion::vertical, {0, 0, -1});
  const sph::ParticleSet p = sph::generate_particles(s);
  const double z0 = s.domain.bed_size_m[2] + s.bodies[0].initial_gap_m;  // bed surface + gap
  double lowest = 1e9;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != static_cast<std::uint8_t>(sph::ParticleKind::body)) continue;
    const double dx = p.x[i] - 0.05, dy = p.y[i] - 0.05;
    EXPECT_LE(std::sqrt(dx * dx + dy * dy), 0.03);
    EXPECT_GE(p.z[i], z0);
    lowest = std::min(lowest, p.z[i]);
  }
  EXPECT_NEAR(lowest, z0 + 0.002, 1e-12);  // first layer half a spacing above the face
}

TEST(MassProperties, CylinderMatchesClosedForm) {
  const sph::BodyGeometry g{sph::BodyShape::cylinder, 0.0415, 0.15};
  const sph::MassProperties mp = sph::mass_properties(g, 1.5);
  EXPECT_NEAR(mp.centre_of_mass.z, 0.075, 1e-6);
  EXPECT_NEAR(mp.principal_inertia.z / (0.5 * 1.5 * 0.0415 * 0.0415), 1.0, 2e-3);
  const double ixx = 1.5 * (3 * 0.0415 * 0.0415 + 0.15 * 0.15) / 12.0;
  EXPECT_NEAR(mp.principal_inertia.x / ixx, 1.0, 2e-3);
}

TEST(MassProperties, HemisphereNoseCentroid) {
  // Solid hemisphere + cylinder: centroid from the composite-body formula.
  const double r = 0.02, h = 0.1, pi = M_PI;
  const sph::BodyGeometry g{sph::BodyShape::hemisphere_nosed, r, h};
  const double vh = 2.0 / 3.0 * pi * r * r * r, vc = pi * r * r * (h - r);
  const double zh = r - 3.0 * r / 8.0, zc = r + 0.5 * (h - r);
  const double expected = (vh * zh + vc * zc) / (vh + vc);
  EXPECT_NEAR(sph::mass_properties(g, 2.0).centre_of_mass.z / expected, 1.0, 2e-3);
  EXPECT_NEAR(g.volume(), vh + vc, 1e-15);
}

TEST(LowestPoint, UprightAndTiltedCylinder) {
  const sph::BodyGeometry g{sph::BodyShape::cylinder, 0.04, 0.1};
  const sph::Vec3<double> com_body{0, 0, 0.05};
  const sph::Quaternion<double> upright{};
  EXPECT_NEAR(sph::lowest_point_z(g, {0, 0, 1.0}, upright, com_body), 0.95, 1e-14);
  // Tilted by 90 degrees about x: the axis is horizontal; lowest point is R below the centre.
  const double s = std::sqrt(0.5);
  const sph::Quaternion<double> tilted{s, s, 0, 0};
  EXPECT_NEAR(sph::lowest_point_z(g, {0, 0, 1.0}, tilted, com_body), 0.96, 1e-12);
}

}  // namespace
