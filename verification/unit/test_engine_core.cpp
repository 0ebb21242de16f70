// EngineCore and its pair-term work rule (issue 15, items 2 and 7): the rules both engines
// share around their passes, checked on their own.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "compare.hpp"
#include "sph/physics/constitutive/drucker_prager_model.hpp"
#include "sph/run/engine_core.hpp"
#include "sph/run/pair_term_work.hpp"
#include "test_scenes.hpp"
#include "tolerances.hpp"

namespace {

using sph::Vec3;

/// A particle of mass m under a drag term t = -k v and a constant force per unit mass f,
/// integrated with the engines' kicks: the kick of step n+1 opens with the acceleration of the
/// pass that closed step n, evaluated at the velocity the particle had at that pass. Returns
/// the term's work from PairTermWork and, kick by kick, m t . (v_before + v_after) / 2 h; the
/// trapezoidal rule of before (dt (P^n + P^{n+1}) / 2) in `trapezoid`.
struct DragRun {
  double rule = 0, exact = 0, trapezoid = 0;
};

DragRun run_drag(double damping_rate, unsigned seed) {
  const double m = 0.3, k = 40.0;
  const Vec3<double> f{0.5, -1.0, -9.81};
  Vec3<double> v{1.0, 0.2, -4.0};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dt_of(1e-3, 4e-3);
  sph::PairTermWork work;
  DragRun out;
  // The pass at construction: the acceleration at v^0, no closing kick before it.
  Vec3<double> t = -k * v, a = t + f;
  double power = m * dot(v, t);
  work.close({power, m * dot(a, t)}, 0.0, 1.0);
  for (int step = 0; step < 60; ++step) {
    const double h = 0.5 * dt_of(rng);
    const double d = std::exp(-damping_rate * h);
    // Opening kick with the last pass's a.
    out.rule += work.open(h);
    Vec3<double> before = v;
    Vec3<double> after = v + h * a;
    out.exact += m * dot(t, 0.5 * (before + after)) * h;
    v = d * after;
    const double power_before = power;
    // The pass at the kicked velocity.
    t = -k * v;
    a = t + f;
    power = m * dot(v, t);
    // Closing kick.
    before = v;
    after = v + h * a;
    out.exact += m * dot(t, 0.5 * (before + after)) * h;
    out.rule += work.close({power, m * dot(a, t)}, h, d);
    out.trapezoid += h * (power_before + power);
    v = d * after;
  }
  return out;
}

TEST(PairTermWork, EqualsTheKickByKickWorkOfADragForce) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const DragRun r = run_drag(0.0, seed);
    ASSERT_LT(r.exact, 0.0) << "drag takes energy out";
    EXPECT_TRUE(sph::test::relative_close(r.rule, r.exact, sph::test::kKickWorkRoundOff)) << "seed " << seed;
    // The rule it replaces is off by the weighting half a step late: far outside round-off.
    EXPECT_GT(std::fabs(r.trapezoid - r.exact) / std::fabs(r.exact), 1e3 * sph::test::kKickWorkRoundOff)
        << "this test could not tell the rules apart";
  }
}

TEST(PairTermWork, HoldsUnderSettlingDamping) {
  const DragRun r = run_drag(200.0, 7u);
  EXPECT_TRUE(sph::test::relative_close(r.rule, r.exact, sph::test::kKickWorkRoundOff));
}

TEST(PairTermWork, RestoredStateContinuesTheSameWork) {
  sph::PairTermWork a;
  a.close({-3.0, 120.0}, 1e-3, 0.9);
  sph::PairTermWork b;
  b.restore(a.opening_power_w(), a.along_acceleration_w_s());
  EXPECT_EQ(a.open(2e-3), b.open(2e-3));
}

sph::Scene pad_scene() { return sph::test::small_impact(0.005, 0.05, sph::BodyMotion::vertical, {0.0, 0.0, -3.0}); }

TEST(EngineCore, TimeStepIsTheSmallerOfTheSpecLimits) {
  const sph::Scene scene = pad_scene();
  sph::EngineCore core(scene);
  const double h = scene.smoothing_length_m();
  const double c = sph::DruckerPragerModel::wave_speed(sph::derived_material(scene), scene.material.density_kg_m3);
  EXPECT_EQ(core.sound_speed(), c);
  // CFL-limited: C h / (c_s + |v|max); the body at rest adds g to |a|max, which is not limiting.
  double dt = core.begin_step(4.0 * 4.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(dt, scene.numerics.cfl_number * h / (c + 4.0));
  // Force-limited: f sqrt(h / |a|max).
  dt = core.begin_step(0.0, 1e10 * 1e10, 1.0);
  EXPECT_DOUBLE_EQ(dt, scene.numerics.force_time_step_factor * std::sqrt(h / 1e10));
  // A body's linear acceleration |F/M + g| counts.
  const double body_sums[6] = {0.0, 0.0, 1e9 * scene.bodies[0].mass_kg, 0.0, 0.0, 0.0};
  core.set_loads(body_sums, {});
  dt = core.begin_step(0.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(dt, scene.numerics.force_time_step_factor * std::sqrt(h / (1e9 - scene.numerics.gravity_m_s2)));
}

TEST(EngineCore, AStepCutAtTheLimitEndsExactlyThere) {
  sph::EngineCore core(pad_scene());
  const double full = core.begin_step(0.0, 0.0, 1.0);
  core.end_step();
  const double limit = 1.3 * full + core.time();
  core.begin_step(0.0, 0.0, limit);
  core.end_step();
  const double cut = core.begin_step(0.0, 0.0, limit);
  EXPECT_LT(cut, full);
  core.end_step();
  EXPECT_EQ(core.time(), limit);
  EXPECT_EQ(core.step(), 3);
}

TEST(EngineCore, KicksCarryTheImpulsesOfWallsAndGravity) {
  const sph::Scene scene = pad_scene();
  sph::EngineCore core(scene);
  core.set_soil_mass(2.0);
  core.release_bodies();
  const double sums[6] = {0, 0, 0, 0, 0, 0};
  core.set_loads(sums, {0.0, 0.0, 5.0});  // the rest pushes the walls down by 5 N: they push back up
  EXPECT_EQ(core.wall_force().z, -5.0);
  core.kick_bodies(1e-3);
  sph::StepDiagnostics d;
  core.add_diagnostics(d, 0.0);
  EXPECT_DOUBLE_EQ(d.wall_impulse.z, -5e-3);
  EXPECT_DOUBLE_EQ(d.gravity_impulse.z, -1e-3 * (2.0 + scene.bodies[0].mass_kg) * scene.numerics.gravity_m_s2);
  EXPECT_DOUBLE_EQ(d.bodies[0].velocity.z, -3.0 - 1e-3 * scene.numerics.gravity_m_s2);
}

TEST(EngineCore, SaveAndRestoreKeepTheAccounting) {
  sph::EngineCore a(pad_scene());
  a.set_soil_mass(1.5);
  a.close_kick({-2.0, 50.0}, {0.5, -3.0}, 1e-4, 1.0);
  a.begin_step(0.0, 0.0, 1.0);
  a.open_kick(1e-4);
  a.end_step();
  struct Named final : sph::Engine {
    void step(double) override {}
    sph::StepDiagnostics diagnostics() override { return {}; }
    std::vector<sph::BodyDiagnostics> body_diagnostics() override { return {}; }
    void copy_particles(sph::ParticleSet&) override {}
    void release_bodies() override {}
    void hold_bodies() override {}
    void set_settling(bool) override {}
    void save_state(sph::EngineState&) override {}
    void restore_state(const sph::EngineState&) override {}
    double time() const override { return 0; }
    std::int64_t step_count() const override { return 0; }
    std::size_t particle_count() const override { return 0; }
    std::string name() const override { return "test"; }
    std::string precision() const override { return "float64"; }
    std::string device_description() const override { return ""; }
  } named;
  const sph::EngineState saved = a.save(named);
  // Through the checkpoint's record, as a restart reads it.
  const sph::EngineState read = sph::EngineState::from_records(saved.common_record(), {});
  sph::EngineCore b(pad_scene());
  b.restore(read);
  a.open_kick(2e-4);
  b.open_kick(2e-4);
  EXPECT_EQ(a.accumulated().viscous_dissipated, b.accumulated().viscous_dissipated);
  EXPECT_EQ(a.accumulated().artificial_stress_work, b.accumulated().artificial_stress_work);
  EXPECT_EQ(b.soil_mass(), 1.5);
  EXPECT_EQ(b.time(), a.time());
  EXPECT_EQ(b.step(), 1);
}

}  // namespace
