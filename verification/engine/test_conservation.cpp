// SPEC 4: momentum of soil + body + walls is conserved to round-off in a short impact, and
// the body force equals m (g - a) (up to the sign convention: a = F/M + g).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/scene/scene_enums.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

// Under every boundary treatment (physics/boundary/): each one's pair forces are equal and
// opposite (test_boundary_treatments.cpp), so the whole system conserves momentum however the
// boundary's stress is made.
TEST(Conservation, MomentumOfSoilBodyAndWallsInAnImpact) {
  for (sph::BoundaryTreatment treatment : sph::enum_values<sph::BoundaryTreatment>()) {
    SCOPED_TRACE(std::string("boundary_treatment ") + sph::to_string(treatment));
    // A free (6-DOF) body hitting the bed obliquely while spinning, so that every component
    // of the momentum and every pair kind (soil-soil, soil-body, soil-wall, body-wall) acts.
    sph::Scene scene = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::free, {0.4, -0.2, -3.0});
    scene.bodies[0].angular_velocity_rad_s = {0.0, 5.0, 20.0};
    scene.numerics.boundary_treatment = treatment;
    sph::reference::CpuEngineOptions options;
    options.track_wall_reaction = true;
    sph::reference::CpuEngine engine(scene, sph::generate_particles(scene), options);
    engine.release_bodies();
    const sph::StepDiagnostics d0 = engine.diagnostics();
    double force_scale = 0;
    for (int s = 0; s < 150; ++s) {
      engine.step();
      force_scale = std::max(force_scale, sph::norm(engine.bodies()[0].force));
    }
    const sph::StepDiagnostics d = engine.diagnostics();
    ASSERT_GT(force_scale, 1.0) << "the body must have hit the soil";
    // Change of momentum = impulse of gravity + impulse of the walls on the rest.
    const sph::Vec3<double> residual = d.momentum - d0.momentum - d.gravity_impulse - d.wall_impulse;
    // Scale: the impulses exchanged (force scale x time); round-off accumulates over ~1e5
    // pair terms a step for 150 steps.
    const double scale = force_scale * d.time_s + sph::norm(d0.momentum);
    RecordProperty(std::string("momentum_residual_relative_") + sph::to_string(treatment),
                   std::to_string(sph::norm(residual) / scale));
    EXPECT_LT(sph::norm(residual) / scale, sph::test::kMomentumRoundOff)
        << "residual " << residual.x << " " << residual.y << " " << residual.z;
  }
}

TEST(Conservation, BodyForceEqualsMassTimesGMinusAcceleration) {
  sph::Scene scene = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::vertical, {0.0, 0.0, -3.0});
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene));
  engine.release_bodies();
  for (int s = 0; s < 60; ++s) engine.step();
  const auto b = engine.body_diagnostics()[0];
  const double m = scene.bodies[0].mass_kg, g = scene.numerics.gravity_m_s2;
  ASSERT_GT(b.force.z, 0.5);
  EXPECT_NEAR(b.force.z, m * (g + b.acceleration.z), 1e-12 * std::fabs(b.force.z));
}

}  // namespace

namespace {

TEST(Settling, HeldBodiesStayPutAndReleaseGivesTheSceneVelocity) {
  sph::Scene scene = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::vertical, {0.0, 0.0, -3.0});
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene));
  engine.hold_bodies();
  engine.set_settling(true);
  const double z0 = engine.body_diagnostics()[0].position.z;
  for (int s = 0; s < 20; ++s) engine.step();
  EXPECT_EQ(engine.body_diagnostics()[0].position.z, z0);
  EXPECT_EQ(engine.body_diagnostics()[0].velocity.z, 0.0);
  engine.set_settling(false);
  engine.release_bodies();
  EXPECT_EQ(engine.body_diagnostics()[0].velocity.z, -3.0);
}

}  // namespace

namespace {

TEST(HemisphereNosedBody, EntersTheBedNoseFirst) {
  // The paper's validation impactor shape (SPEC 2): the nose, not a flat face, meets the soil.
  sph::Scene scene = sph::test::small_impact(0.004, 0.04, sph::BodyMotion::vertical, {0.0, 0.0, -3.0});
  scene.bodies[0].shape = sph::BodyShape::hemisphere_nosed;
  scene.bodies[0].height_m = 0.04;
  scene.bodies[0].mass_kg = 0.5;
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene));
  engine.release_bodies();
  const double z_surface = scene.domain.bed_size_m[2];
  // At t = 0 the lowest point is the nose tip, initial_gap_m above the surface.
  EXPECT_NEAR(engine.body_diagnostics()[0].lowest_point_z, z_surface + scene.bodies[0].initial_gap_m, 1e-12);
  double peak = 0;
  while (engine.time() < 0.004) {
    engine.step();
    peak = std::max(peak, engine.body_diagnostics()[0].force.z);
  }
  const auto b = engine.body_diagnostics()[0];
  EXPECT_GT(z_surface - b.lowest_point_z, 0.0) << "the nose is below the surface";
  EXPECT_GT(peak, 1.0) << "the soil pushed back";
  EXPECT_GT(b.velocity.z, -3.0) << "and slowed the body";
}

}  // namespace

namespace {

TEST(PrescribedMotion, PlateKeepsItsSpeedAndItsDriveWorkClosesTheEnergyBalance) {
  // A plate driven into the bed at 0.5 m/s (the plate-sinkage test of issue 4): its velocity
  // never changes, the soil pushes back, and the energy put in by the drive, -(F + M g).V
  // integrated over time, is what the soil stores and dissipates. (At 1 cm the force is still
  // dominated by the contact transient, rho c_s A v ~ 70 N, so no growth with depth is asserted.)
  constexpr double kSpeed = 0.5;
  sph::Scene scene = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::prescribed, {0.0, 0.0, -kSpeed});
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene));
  engine.release_bodies();
  const sph::StepDiagnostics d0 = engine.diagnostics();
  const double z0 = d0.bodies[0].position.z;
  const double duration = (scene.bodies[0].initial_gap_m + 0.01) / kSpeed;  // 1 cm into the bed
  while (engine.time() < duration) engine.step();
  const sph::StepDiagnostics d = engine.diagnostics();
  const auto& b = d.bodies[0];
  EXPECT_EQ(b.velocity.z, -kSpeed);
  EXPECT_EQ(b.velocity.x, 0.0);
  EXPECT_NEAR(b.position.z, z0 - kSpeed * d.time_s, 1e-12);
  EXPECT_GT(b.force.z, 1.0) << "the soil pushes back";
  ASSERT_GT(d.energy.drive_work, 0.0) << "the drive pushes the plate down against the soil";
  const double balance = std::fabs(d.energy.total() - d0.energy.total()) / d.energy.drive_work;
  RecordProperty("energy_balance_relative", std::to_string(balance));
  std::printf("drive work %.4g J, balance error %.3g of it\n", d.energy.drive_work, balance);
  EXPECT_LT(balance, sph::test::kDrivenEnergyBalance);
}

}  // namespace
