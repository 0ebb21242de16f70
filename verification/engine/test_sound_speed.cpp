// One sound speed (issue 15, item 7): the artificial viscosity uses the c_s of the CFL limit,
// c_s(rho0) = sqrt((K + 4G/3) / rho0) (SPEC 1; EngineCore::sound_speed), not c_s of each
// particle's current density.
#include <gtest/gtest.h>

#include <cmath>

#include "compare.hpp"
#include "sph/physics/artificial_terms.hpp"
#include "sph/physics/constitutive/drucker_prager_model.hpp"
#include "sph/physics/kernels.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

TEST(SoundSpeed, TheViscosityUsesTheBedsSoundSpeedAtAnyDensity) {
  const double dp = 0.004;
  sph::Scene scene = sph::test::soil_box(0.1, 0.1, 0.05, dp, 0.0);
  const double rho0 = scene.material.density_kg_m3;
  const double rho = 0.8 * rho0;  // a dilated pair: c_s(rho) would be 11.8 % above c_s(rho0)
  const double m = rho0 * dp * dp * dp;
  const double speed = 0.5;
  sph::ParticleSet p;
  p.push(0.05, 0.05, 0.02, m, rho, sph::ParticleKind::soil);
  p.push(0.05 + dp, 0.05, 0.02, m, rho, sph::ParticleKind::soil);
  p.vx = {speed, -speed};  // approaching: the viscosity acts
  sph::reference::CpuEngine engine(scene, p);
  constexpr double kDt = 1e-9;
  engine.step(kDt);
  const double dissipated = engine.diagnostics().energy.viscous_dissipated;

  const double h = scene.smoothing_length_m();
  const double c0 = sph::DruckerPragerModel::wave_speed(sph::derived_material(scene), rho0);
  const sph::Vec3<double> x_ij{-dp, 0.0, 0.0}, v_ij{2 * speed, 0.0, 0.0};
  const double pi_ij = sph::artificial_viscosity(dot(v_ij, x_ij), norm2(x_ij), h, c0, rho,
                                                 scene.numerics.viscosity_alpha, scene.numerics.viscosity_beta);
  const double grad_factor =
      sph::with_kernel(scene.numerics.kernel, h, [&](auto kernel) { return kernel.gradient_factor(dp); });
  // Work rate of the pair's viscous forces: -m_i m_j Pi_ij v_ij . grad_i W; dissipated = -dt of it.
  const double expected = kDt * m * m * pi_ij * grad_factor * dot(v_ij, x_ij);
  ASSERT_GT(expected, 0.0);
  std::printf("viscous dissipation over %.0e s: %.9g J, pair formula at c_s(rho0) %.9g J\n", kDt, dissipated,
              expected);
  EXPECT_TRUE(sph::test::relative_close(dissipated, expected, sph::test::kViscousSoundSpeed));
}

}  // namespace
