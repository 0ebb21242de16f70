// A body of several pads (BodyParams::pad_offsets_m: a lander, four footpads on one rigid
// body), through the code both engines share (geometry, mass properties, generation, rigid-body
// set-up): its mass properties are the pads' by the parallel-axis theorem, its particles are
// each pad's, and on a symmetric bed it moves as four separate footpads of a quarter of its
// mass each do, with the sum of their forces.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/bodies/body_geometry.hpp"
#include "sph/bodies/host_rigid_body.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

constexpr double kDp = 0.005, kDiameter = 0.04, kArm = 0.045;

/// A 4-pad lander of 2 kg centred on a 0.2 x 0.2 x 0.03 m bed, falling at 2 m/s.
sph::Scene lander_scene() {
  sph::Scene s = sph::test::soil_box(0.2, 0.2, 0.03, kDp);
  s.name = "test-lander";
  sph::BodyParams b;
  b.name = "lander";
  b.diameter_m = kDiameter;
  b.height_m = 0.02;
  b.mass_kg = 2.0;
  b.initial_gap_m = 0.001;
  b.position_xy_m = {0.1, 0.1};
  b.velocity_m_s = {0, 0, -2};
  b.pad_offsets_m = {{-kArm, -kArm}, {kArm, -kArm}, {-kArm, kArm}, {kArm, kArm}};
  s.bodies.push_back(b);
  return s;
}

/// The same pads as four separate bodies of a quarter of the mass each.
sph::Scene four_pads_scene() {
  sph::Scene s = lander_scene();
  const sph::BodyParams lander = s.bodies[0];
  s.bodies.clear();
  for (std::size_t p = 0; p < 4; ++p) {
    sph::BodyParams b = lander;
    b.name = "pad" + std::to_string(p);
    b.mass_kg = lander.mass_kg / 4;
    b.pad_offsets_m = {{0.0, 0.0}};
    b.position_xy_m = {lander.position_xy_m[0] + lander.pad_offsets_m[p][0],
                       lander.position_xy_m[1] + lander.pad_offsets_m[p][1]};
    s.bodies.push_back(b);
  }
  return s;
}

TEST(Lander, MassPropertiesAreThePadsByTheParallelAxisTheorem) {
  const sph::Scene s = lander_scene();
  const sph::BodyGeometry g = sph::BodyGeometry::from(s.bodies[0]);
  ASSERT_EQ(g.pads.size(), 4u);
  sph::BodyParams one = s.bodies[0];
  one.pad_offsets_m = {{0.0, 0.0}};
  one.mass_kg = 0.5;
  const sph::MassProperties pad = sph::mass_properties(sph::BodyGeometry::from(one), 0.5);
  const sph::MassProperties all = sph::mass_properties(g, 2.0);
  EXPECT_NEAR(all.centre_of_mass.x, 0.0, 1e-15);
  EXPECT_NEAR(all.centre_of_mass.y, 0.0, 1e-15);
  EXPECT_EQ(all.centre_of_mass.z, pad.centre_of_mass.z);
  const double shift = 0.5 * kArm * kArm;  // m d^2 for each pad and axis
  EXPECT_NEAR(all.principal_inertia.x, 4 * (pad.principal_inertia.x + shift), 1e-15);
  EXPECT_NEAR(all.principal_inertia.y, 4 * (pad.principal_inertia.y + shift), 1e-15);
  EXPECT_NEAR(all.principal_inertia.z, 4 * (pad.principal_inertia.z + 2 * shift), 1e-15);
  EXPECT_NEAR(all.product_xy, 0.0, 1e-18);
  EXPECT_NEAR(g.volume(), 4 * sph::BodyGeometry::from(one).volume(), 1e-18);
  // A point under a pad's axis is inside, one between the pads is not.
  EXPECT_TRUE(g.inside({kArm, -kArm, 0.01}));
  EXPECT_FALSE(g.inside({0.0, 0.0, 0.01}));
  // Lowest point: the pads' bottom, also when tilted (the lowest pad's rim).
  const sph::HostRigidBody body = sph::make_host_rigid_body(s.bodies[0], 0.03);
  EXPECT_NEAR(sph::lowest_point_z(g, body.state.position, {}, body.com_body_frame), 0.031, 1e-15);
  const double a = 0.1;  // rotation about x by a: the pads at y = -arm go down
  const sph::Quaternion<double> q{std::cos(a / 2), std::sin(a / 2), 0.0, 0.0};
  const sph::Vec3<double> offset = sph::rotate(q, sph::Vec3<double>{kArm, -kArm, 0.0} - body.com_body_frame);
  const double rim = 0.5 * kDiameter * std::sin(a);
  EXPECT_NEAR(sph::lowest_point_z(g, body.state.position, q, body.com_body_frame), body.state.position.z + offset.z - rim,
              1e-15);
}

TEST(Lander, ItsParticlesAreThoseOfItsPads) {
  const sph::ParticleCounts lander = sph::count_particles(lander_scene());
  const sph::ParticleCounts pads = sph::count_particles(four_pads_scene());
  EXPECT_EQ(lander.body, pads.body);
  ASSERT_EQ(pads.per_body.size(), 4u);
  EXPECT_EQ(lander.body, 4 * pads.per_body[0]);
  const sph::ParticleSet p = sph::generate_particles(lander_scene()), q = sph::generate_particles(four_pads_scene());
  ASSERT_EQ(p.size(), q.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p.x[i], q.x[i], 1e-15);
    EXPECT_NEAR(p.y[i], q.y[i], 1e-15);
    EXPECT_EQ(p.z[i], q.z[i]);
  }
}

TEST(Lander, MovesAsItsFourPadsDoSeparatelyOnASymmetricBed) {
  const sph::Scene one = lander_scene(), four = four_pads_scene();
  sph::reference::CpuEngine lander(one, sph::generate_particles(one));
  sph::reference::CpuEngine pads(four, sph::generate_particles(four));
  lander.release_bodies();
  pads.release_bodies();
  double peak = 0;
  for (int s = 0; s < 40; ++s) {
    lander.step();
    pads.step();
    peak = std::max(peak, lander.bodies()[0].force.z);
  }
  ASSERT_GT(peak, 10.0) << "the pads must have hit the soil";
  double force = 0;
  for (const sph::HostRigidBody& b : pads.bodies()) force += b.force.z;
  const double tol = sph::test::kRankCountRoundOff;  // the same terms, summed in another order
  EXPECT_NEAR(lander.bodies()[0].force.z, force, tol * peak);
  for (const sph::HostRigidBody& b : pads.bodies()) {
    EXPECT_NEAR(b.force.z, 0.25 * force, tol * peak) << "symmetric bed: each pad a quarter";
    EXPECT_NEAR(b.state.velocity.z, lander.bodies()[0].state.velocity.z, tol * 2.0);
    EXPECT_NEAR(b.state.position.z, lander.bodies()[0].state.position.z, tol * 0.02);
  }
  // By symmetry no torque on the lander, nor a horizontal force, beyond round-off.
  EXPECT_LT(sph::norm(lander.bodies()[0].torque), tol * peak * kArm);
  const sph::BodyDiagnostics d = lander.body_diagnostics()[0];
  EXPECT_NEAR(d.lowest_point_z, pads.body_diagnostics()[0].lowest_point_z, 1e-15);
}

}  // namespace
