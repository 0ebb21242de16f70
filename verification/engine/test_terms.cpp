// Compile-time physics (issue 16 item 3, formulation.hpp FormulationTerms): a run without the
// artificial stress (epsilon = 0) takes passes compiled without it; they must give the general
// passes' result bit for bit (the general ones add F^n (R_i + R_j) = 0 exactly), and a scene with
// epsilon > 0 must keep the term.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "compare.hpp"
#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "test_scenes.hpp"

namespace {

using sph::test::same_bits;

sph::ParticleSet run(const sph::Scene& scene, bool specialise, int steps) {
  sph::reference::CpuEngineOptions options;
  options.specialise_terms = specialise;
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene), options);
  engine.release_bodies();
  for (int s = 0; s < steps; ++s) engine.step();
  return engine.particles();
}

TEST(FormulationTerms, WithoutArtificialStressTheSpecialisedPassesAreTheGeneralOnesBitForBit) {
  sph::Scene scene = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::vertical, {0.0, 0.0, -3.0});
  scene.numerics.artificial_stress_epsilon = 0.0;
  const sph::ParticleSet a = run(scene, true, 80), b = run(scene, false, 80);
  EXPECT_TRUE(same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z)) << "positions";
  EXPECT_TRUE(same_bits(a.vx, b.vx) && same_bits(a.vy, b.vy) && same_bits(a.vz, b.vz)) << "velocities";
  EXPECT_TRUE(same_bits(a.sxx, b.sxx) && same_bits(a.szz, b.szz) && same_bits(a.sxz, b.sxz)) << "stresses";
}

TEST(FormulationTerms, WithArtificialStressTheTermStays) {
  // The same impact with epsilon > 0 differs from epsilon = 0 (the impact puts soil in tension
  // at the pad's rim): the dispatch did not drop the term.
  sph::Scene scene = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::vertical, {0.0, 0.0, -3.0});
  const sph::ParticleSet with = run(scene, true, 80);
  scene.numerics.artificial_stress_epsilon = 0.0;
  const sph::ParticleSet without = run(scene, true, 80);
  EXPECT_FALSE(same_bits(with.vz, without.vz));
}

}  // namespace
