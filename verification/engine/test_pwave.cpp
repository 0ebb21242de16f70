// SPEC 4: a P-wave in a laterally confined column travels at c_s = sqrt((K + 4G/3)/rho)
// (60.8 m/s for TJ-1) with stress jump rho0 c_s dv. The column falls at dv onto the fixed
// floor (no gravity, no initial stress); the compression front climbs from the floor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

/// Mean sigma_zz per lattice layer of soil, from the bottom up.
std::vector<double> layer_stress(const sph::ParticleSet& p, double dp, std::size_t layers) {
  std::vector<double> sum(layers, 0.0), count(layers, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != static_cast<std::uint8_t>(sph::ParticleKind::soil)) continue;
    const auto k = static_cast<std::size_t>(std::max(0.0, std::floor(p.z[i] / dp)));
    if (k < layers) {
      sum[k] += p.szz[i];
      count[k] += 1;
    }
  }
  for (std::size_t k = 0; k < layers; ++k) sum[k] /= std::max(1.0, count[k]);
  return sum;
}

/// Height where the layer stress first falls to half the jump, scanning down from the top.
double front_height(const std::vector<double>& s, double half_jump, double dp) {
  for (std::size_t k = s.size() - 1; k > 0; --k) {
    if (s[k - 1] <= -half_jump && s[k] > -half_jump) {
      const double t = (-half_jump - s[k - 1]) / (s[k] - s[k - 1]);
      return (static_cast<double>(k - 1) + 0.5 + t) * dp;
    }
  }
  return 0.0;
}

TEST(PWave, SpeedAndStressJumpInAConfinedColumn) {
  const double dp = 0.004, height = 0.4, dv = 0.01;
  sph::Scene scene = sph::test::soil_box(0.016, 0.016, height, dp, 0.0);
  sph::ParticleSet particles = sph::generate_particles(scene);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    particles.sxx[i] = particles.syy[i] = particles.szz[i] = 0.0;
    if (particles.kind[i] == static_cast<std::uint8_t>(sph::ParticleKind::soil)) particles.vz[i] = -dv;
  }
  sph::reference::CpuEngine engine(scene, std::move(particles));
  const sph::DruckerPragerMaterial<double> m = sph::derived_material(scene);
  const double c = sph::p_wave_speed(m, scene.material.density_kg_m3);
  const double jump = scene.material.density_kg_m3 * c * dv;
  const auto layers = static_cast<std::size_t>(std::lround(height / dp));
  std::map<double, double> front;  // time -> front height
  for (double t_probe : {0.0015, 0.0045}) {
    while (engine.time() < t_probe) engine.step();
    const std::vector<double> s = layer_stress(engine.particles(), dp, layers);
    front[engine.time()] = front_height(s, 0.5 * jump, dp);
    if (t_probe > 0.004) {
      // Plateau behind the front, away from the floor and the front.
      const double z_front = front[engine.time()];
      double plateau = 0;
      int n = 0;
      for (std::size_t k = 0; k < layers; ++k) {
        const double z = (static_cast<double>(k) + 0.5) * dp;
        if (z > 0.04 && z < z_front - 0.04) { plateau += s[k]; ++n; }
      }
      ASSERT_GT(n, 5);
      EXPECT_NEAR(-plateau / n / jump, 1.0, sph::test::kPWaveSpeed) << "stress jump";
    }
  }
  const auto first = front.begin(), second = std::next(first);
  const double speed = (second->second - first->second) / (second->first - first->first);
  EXPECT_NEAR(speed / c, 1.0, sph::test::kPWaveSpeed) << "measured " << speed << " m/s, expected " << c;
}

}  // namespace
