// The CPU engine's symmetric pair loop (each pair's term once, added to both particles;
// pair_schedule.hpp) against its gather loop (each particle over its own neighbours, every pair
// twice): the same terms in another order, so the same impact to round-off, under every boundary
// treatment (their present() and pair rules must treat (i, j) and (j, i) alike) and with the
// repulsive layer and the wall reactions on (every pair kind acts).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "sph/particles/generate.hpp"
#include "sph/reference/cpu_engine.hpp"
#include "sph/scene/scene_enums.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

struct Outcome {
  sph::ParticleSet particles;
  sph::BodyDiagnostics body;
  double peak_force = 0;
};

Outcome run(const sph::Scene& scene, sph::reference::PairLoop loop, int steps) {
  sph::reference::CpuEngineOptions options;
  options.pair_loop = loop;
  options.track_wall_reaction = true;
  sph::reference::CpuEngine engine(scene, sph::generate_particles(scene), options);
  engine.release_bodies();
  Outcome o;
  for (int s = 0; s < steps; ++s) {
    engine.step();
    o.peak_force = std::max(o.peak_force, sph::norm(engine.bodies()[0].force));
  }
  o.particles = engine.particles();
  o.body = engine.body_diagnostics()[0];
  return o;
}

TEST(CpuPairLoop, SymmetricAndGatherLoopsGiveTheSameImpactToRoundOff) {
  const double tol = sph::test::kPairOrderRoundOff;
  for (sph::BoundaryTreatment treatment : sph::enum_values<sph::BoundaryTreatment>()) {
    SCOPED_TRACE(std::string("boundary_treatment ") + sph::to_string(treatment));
    // An oblique, spinning free body: every component of force and torque acts.
    sph::Scene scene = sph::test::small_impact(0.005, 0.05, sph::BodyMotion::free, {0.4, -0.2, -3.0});
    scene.bodies[0].angular_velocity_rad_s = {0.0, 5.0, 20.0};
    scene.numerics.boundary_treatment = treatment;
    scene.numerics.boundary_repulsion_strength_m2_s2 = 5.0;
    const Outcome a = run(scene, sph::reference::PairLoop::symmetric, 80);
    const Outcome b = run(scene, sph::reference::PairLoop::gather, 80);
    ASSERT_GT(b.peak_force, 1.0) << "the body must have hit the soil";
    // Particles in the same (sorted) order: both loops sort at the same builds.
    ASSERT_EQ(a.particles.size(), b.particles.size());
    double dx = 0, dv = 0, ds = 0, v_scale = 0, s_scale = 0;
    for (std::size_t i = 0; i < a.particles.size(); ++i) {
      ASSERT_EQ(a.particles.id[i], b.particles.id[i]);
      dx = std::max({dx, std::fabs(a.particles.x[i] - b.particles.x[i]), std::fabs(a.particles.z[i] - b.particles.z[i])});
      dv = std::max(dv, std::fabs(a.particles.vz[i] - b.particles.vz[i]));
      ds = std::max(ds, std::fabs(a.particles.szz[i] - b.particles.szz[i]));
      v_scale = std::max(v_scale, std::fabs(b.particles.vz[i]));
      s_scale = std::max(s_scale, std::fabs(b.particles.szz[i]));
    }
    const double force_difference = sph::norm(a.body.force - b.body.force);
    RecordProperty("force_difference_relative_" + std::string(sph::to_string(treatment)),
                   std::to_string(force_difference / b.peak_force));
    std::printf("%s: body force %.3g, positions %.3g dp, v_z %.3g, sigma_zz %.3g (relative)\n",
                sph::to_string(treatment), force_difference / b.peak_force, dx / 0.005, dv / v_scale, ds / s_scale);
    EXPECT_LT(force_difference, tol * b.peak_force);
    EXPECT_LT(sph::norm(a.body.torque - b.body.torque), tol * b.peak_force * 0.05);
    EXPECT_LT(dx, tol * 0.005);
    EXPECT_LT(dv, tol * v_scale);
    EXPECT_LT(ds, tol * s_scale);
    EXPECT_LT(std::fabs(a.body.axial_force_parts.viscosity - b.body.axial_force_parts.viscosity), tol * b.peak_force);
    EXPECT_LT(std::fabs(a.body.axial_force_parts.repulsion - b.body.axial_force_parts.repulsion), tol * b.peak_force);
  }
}

}  // namespace
