// The body's axial force split by the terms of the momentum equation (16) (issue 17 item 4;
// AxialForceParts in sph/run/engine.hpp): each part is the sum of m_k a_k,z over the body's
// particles of one term, so a term that is off gives exactly 0, and in an impact each term that
// is on pushes the descending pad up: the artificial viscosity Pi_ij > 0 between approaching
// particles, the repulsive layer by construction, the stress term as the soil is compressed.
#include <gtest/gtest.h>

#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "test_scenes.hpp"

namespace {

sph::BodyDiagnostics impact(sph::Scene scene, int steps) {
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene));
  engine.release_bodies();
  for (int s = 0; s < steps; ++s) engine.step();
  return engine.body_diagnostics()[0];
}

sph::Scene descending_pad() {
  return sph::test::small_impact(0.005, 0.05, sph::BodyMotion::vertical, {0.0, 0.0, -3.0});
}

TEST(BodyForceParts, EveryTermThatIsOnPushesTheDescendingPadUp) {
  sph::Scene scene = descending_pad();
  scene.numerics.boundary_repulsion_strength_m2_s2 = 10.0;
  const sph::BodyDiagnostics b = impact(scene, 60);
  const sph::AxialForceParts& parts = b.axial_force_parts;
  ASSERT_GT(b.force.z, 0.5) << "the pad must be in the soil";
  EXPECT_GT(parts.viscosity, 0.0);
  EXPECT_GT(parts.repulsion, 0.0);
  EXPECT_GT(parts.stress(b.force.z), 0.0);
  // The stress term carries most of the load; the others are corrections (the viscosity's
  // Pi_ij ~ alpha c h |v_ij . x_ij| / (rho r^2) against sigma / rho^2).
  EXPECT_GT(parts.stress(b.force.z), parts.viscosity);
  EXPECT_NE(parts.artificial_stress, 0.0) << "the pad's rim puts soil in tension";
}

TEST(BodyForceParts, ATermThatIsOffGivesExactlyZero) {
  sph::Scene scene = descending_pad();
  scene.numerics.viscosity_alpha = 0.0;
  scene.numerics.viscosity_beta = 0.0;
  scene.numerics.artificial_stress_epsilon = 0.0;
  const sph::BodyDiagnostics b = impact(scene, 60);
  ASSERT_GT(b.force.z, 0.5) << "the pad must be in the soil";
  EXPECT_EQ(b.axial_force_parts.viscosity, 0.0);
  EXPECT_EQ(b.axial_force_parts.artificial_stress, 0.0);
  EXPECT_EQ(b.axial_force_parts.repulsion, 0.0);
  EXPECT_EQ(b.axial_force_parts.stress(b.force.z), b.force.z);
}

}  // namespace
