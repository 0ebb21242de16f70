// SPEC 4: a P-wave in a laterally confined column travels at c_s = sqrt((K + 4G/3)/rho)
// (60.8 m/s for TJ-1) with stress jump rho0 c_s dv.
//
// Set-up: no gravity, soil at rest under a uniaxial-strain stress (sigma_xx = sigma_yy =
// nu/(1-nu) sigma_zz) that steps smoothly from sigma_zz = -J below z_mid to 0 above it,
//   sigma0(z) = -J S(z - z_mid),  S(u) = (1 - tanh(u / w)) / 2,  w = 20 mm >> h.
// By d'Alembert the step splits into two waves of half its size; above z_mid, once they have
// separated, sigma_zz = -J/2 S(z - z_mid - c t) and the soil behind the front moves at
// dv = J / (2 rho c). The front position is measured as
//   z_f = z_mid + int_{z_mid}^{top} sigma_zz dz / (-J/2),
// which is z_mid + c t for d'Alembert's solution and, being the k -> 0 Fourier component of the
// wave, moves at the long-wave speed that SPEC states even though the kernel disperses the
// short waves of the step (a level crossing would lag by their slower group velocity). Everything starts at rest, so the side walls disturb only the
// soil behind the front, and the walls are no-slip: the bed is wide (0.24 m) and the
// measurement uses a central column of particles before any disturbance from the walls
// (travelling at c from the walls at t = 0) can reach it: t < 0.12 m / c = 2 ms.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

struct ColumnProfile {
  std::vector<double> stress, velocity;  // layer means of sigma_zz and v_z
};

ColumnProfile central_profile(const sph::ParticleSet& p, double dp, std::size_t layers, double xc, double yc,
                              double half_width) {
  ColumnProfile c;
  c.stress.assign(layers, 0.0);
  c.velocity.assign(layers, 0.0);
  std::vector<double> count(layers, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != static_cast<std::uint8_t>(sph::ParticleKind::soil)) continue;
    if (std::fabs(p.x[i] - xc) > half_width || std::fabs(p.y[i] - yc) > half_width) continue;
    const double k = std::floor(p.z[i] / dp);
    if (k < 0 || k >= static_cast<double>(layers)) continue;
    const auto l = static_cast<std::size_t>(k);
    c.stress[l] += p.szz[i];
    c.velocity[l] += p.vz[i];
    count[l] += 1;
  }
  for (std::size_t l = 0; l < layers; ++l) {
    c.stress[l] /= std::max(1.0, count[l]);
    c.velocity[l] /= std::max(1.0, count[l]);
  }
  return c;
}

TEST(PWave, SpeedAndStressJumpInAConfinedColumn) {
  const double dp = 0.005, width = 0.24, height = 0.36, jump = 1000.0, w = 0.02, z_mid = 0.15;
  sph::Scene scene = sph::test::soil_box(width, width, height, dp, 0.0);
  sph::ParticleSet particles = sph::generate_particles(scene);
  const double nu = scene.material.poisson_ratio, k_lateral = nu / (1.0 - nu);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    // Walls too: they confine the stressed soil.
    const double szz = -jump * 0.5 * (1.0 - std::tanh((particles.z[i] - z_mid) / w));
    particles.szz[i] = szz;
    particles.sxx[i] = particles.syy[i] = k_lateral * szz;
  }
  sph::reference::CpuEngine engine(scene, std::move(particles));
  const sph::DruckerPragerMaterial<double> m = sph::derived_material(scene);
  const double c = sph::p_wave_speed(m, scene.material.density_kg_m3);
  const auto layers = static_cast<std::size_t>(std::lround(height / dp));
  const auto first_upper = static_cast<std::size_t>(std::lround(z_mid / dp));

  std::vector<double> times, fronts;
  for (double t_probe : {0.0007, 0.0013}) {
    while (engine.time() < t_probe) engine.step();
    const ColumnProfile col = central_profile(engine.particles(), dp, layers, 0.5 * width, 0.5 * width, 0.011);
    // Front position from the stress integral over the upper half (see the header comment).
    double integral = 0;
    for (std::size_t l = first_upper; l < layers; ++l) integral += col.stress[l] * dp;
    const double z_front = z_mid + integral / (-0.5 * jump);
    times.push_back(engine.time());
    fronts.push_back(z_front);
    if (t_probe > 0.001) {
      // Between the initial step and the front, compare the stress with d'Alembert's
      //   sigma_zz = -J/2 [S(z - z_mid - c t) + S(z - z_mid + c t)]
      // and check the jump against rho c dv for the particle velocity measured there.
      const double ct = c * engine.time();
      auto step = [w](double u) { return 0.5 * (1.0 - std::tanh(u / w)); };
      double stress = 0, expected = 0, velocity = 0;
      int n = 0;
      for (std::size_t l = first_upper; l < layers; ++l) {
        const double z = (static_cast<double>(l) + 0.5) * dp;
        if (z > z_mid + 0.5 * w && z < z_front - 1.5 * w) {
          stress += col.stress[l];
          expected += -0.5 * jump * (step(z - z_mid - ct) + step(z - z_mid + ct));
          velocity += col.velocity[l];
          ++n;
        }
      }
      ASSERT_GE(n, 4) << "front at " << z_front;
      EXPECT_NEAR(stress / expected, 1.0, sph::test::kPWaveSpeed) << "stress behind the front";
      EXPECT_NEAR(-stress / (scene.material.density_kg_m3 * c * velocity), 1.0, sph::test::kPWaveSpeed)
          << "stress jump against rho c dv, dv = " << velocity / n;
    }
  }
  const double speed = (fronts[1] - fronts[0]) / (times[1] - times[0]);
  RecordProperty("measured_speed_m_s", std::to_string(speed));
  EXPECT_NEAR(speed / c, 1.0, sph::test::kPWaveSpeed) << "measured " << speed << " m/s, expected " << c;
}

}  // namespace
