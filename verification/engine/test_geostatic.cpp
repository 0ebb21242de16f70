// SPEC 4: a geostatic column keeps sigma_v = rho0 g d within 2 % away from the free surface.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

TEST(Geostatic, ColumnKeepsLithostaticVerticalStress) {
  const double dp = 0.005, height = 0.2;
  sph::Scene scene = sph::test::soil_box(0.04, 0.04, height, dp);
  scene.initial_state.settling_damping_per_s = 200.0;
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene));
  engine.set_settling(true);
  while (engine.time() < 0.02) engine.step();
  const sph::ParticleSet& p = engine.particles();
  const double rho_g = scene.material.density_kg_m3 * scene.numerics.gravity_m_s2;
  const double h = scene.smoothing_length_m();
  int checked = 0;
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != static_cast<std::uint8_t>(sph::ParticleKind::soil)) continue;
    const double depth = height - p.z[i];
    if (depth < 2.0 * h) continue;  // the kernel is truncated near the free surface
    const double expected = -rho_g * depth;
    worst = std::max(worst, std::fabs(p.szz[i] / expected - 1.0));
    ++checked;
  }
  ASSERT_GT(checked, 500);
  EXPECT_LT(worst, sph::test::kGeostatic) << "worst relative deviation of sigma_zz from -rho0 g d";
}

}  // namespace
