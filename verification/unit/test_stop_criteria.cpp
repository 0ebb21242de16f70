// The early stop (sph/run/stop_criteria.hpp) on synthetic histories of body diagnostics: at rest
// after a peak, free flight after a rebound, bouncing that must not stop, held bodies, several
// bodies, a creeping body, a spinning one, and a state saved and restored inside the window.
// Times are multiples of dt = 2^-13 s, and the window a whole number of them, so that every
// expected step is exact.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "sph/run/stop_criteria.hpp"

namespace sph {
namespace {

constexpr double kDt = 1.0 / 8192.0;   // s
constexpr int kWindowSteps = 40;       // 4.88 ms
constexpr double kWindow = kWindowSteps * kDt;
constexpr double kMass = 1.5, kG = 9.81, kW = kMass * kG;

Scene scene_with(std::vector<BodyMotion> motions, bool at_rest, bool free_flight) {
  Scene s;
  s.numerics.gravity_m_s2 = kG;
  s.run.end_time_s = 0.15;
  s.run.stop_when.at_rest = at_rest;
  s.run.stop_when.free_flight = free_flight;
  s.run.stop_when.rest_window_s = kWindow;
  s.run.stop_when.flight_window_s = kWindow;
  s.run.stop_when.rest_speed_m_s = 0.005;
  s.run.stop_when.rest_force_ratio = 0.1;
  s.run.stop_when.flight_force_ratio = 0.1;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    BodyParams b;
    b.name = "pad" + std::to_string(i);
    b.mass_kg = kMass;
    b.motion = motions[i];
    s.bodies.push_back(b);
  }
  return s;
}

BodyDiagnostics body(double vz, double fz, double lowest_z) {
  BodyDiagnostics d;
  d.velocity = {0, 0, vz};
  d.force = {0, 0, fz};
  d.lowest_point_z = lowest_z;
  return d;
}

/// One body's history, sampled at step k (impact time k dt).
using History = std::function<BodyDiagnostics(int k)>;

/// Runs the criteria over steps 1..steps of the bodies' histories; the step it fires at, or -1.
int fire_step(const StopCriteria& c, StopCriteria::State& s, const std::vector<History>& h, int steps, int first = 1) {
  for (int k = first; k <= steps; ++k) {
    std::vector<BodyDiagnostics> d;
    for (const History& f : h) d.push_back(f(k));
    if (c.update(s, d, k * kDt, k)) return k;
  }
  return -1;
}

/// An impact: the body lands at 4 m/s at step 0; the soil's force rises to its peak (100 W) at
/// step 24, the body stops at its deepest at step 80 and then stays where it is: from step
/// `rest_from` on its speed is 0 and the force is exactly its weight.
BodyDiagnostics impact_then_rest(int k, int rest_from) {
  const double z0 = 0.1;
  if (k >= rest_from) return body(0.0, kW, z0 - 0.01);
  if (k <= 80) {
    const double vz = -4.0 * (80 - k) / 80.0;
    const double f = k <= 24 ? 100 * kW * k / 24.0 : 100 * kW - (100 * kW - 2 * kW) * (k - 24) / 56.0;
    return body(vz, f, z0 - 0.01 * (1 - std::pow((80 - k) / 80.0, 2)));
  }
  // settling into place: a small decaying oscillation of the speed, the force near 1.5 W
  return body(0.02 * std::sin(0.3 * k) * std::exp(-(k - 80) / 30.0), 1.5 * kW, z0 - 0.01);
}

TEST(StopCriteria, AtRestAfterThePeakStopsOneWindowAfterTheRestBegins) {
  const StopCriteria c(scene_with({BodyMotion::vertical}, true, false));
  ASSERT_TRUE(c.active());
  StopCriteria::State s = c.initial_state();
  const int rest_from = 200;
  const int k = fire_step(c, s, {[&](int i) { return impact_then_rest(i, rest_from); }}, 2000);
  EXPECT_EQ(k, rest_from + kWindowSteps);
  EXPECT_TRUE(s.fired);
  EXPECT_EQ(s.reason, "at_rest");
  EXPECT_EQ(s.fired_step, k);
  EXPECT_EQ(s.fired_time_s, k * kDt);
  EXPECT_EQ(s.bodies[0].rest_since_s, rest_from * kDt);
  EXPECT_NE(s.detail.find("pad0 at rest since impact time"), std::string::npos) << s.detail;
  EXPECT_NE(s.detail.find("step " + std::to_string(k)), std::string::npos) << s.detail;
  // Nothing after the stop: it stays fired and says nothing more.
  EXPECT_FALSE(c.update(s, {impact_then_rest(k + 1, rest_from)}, (k + 1) * kDt, k + 1));
  // The peak force and the deepest point were reached before the stop.
  EXPECT_EQ(s.bodies[0].peak_force_z_n, 100 * kW);
  EXPECT_EQ(s.bodies[0].lowest_z_m, 0.1 - 0.01);
}

TEST(StopCriteria, AtRestIsNotFreeFlightAndTheReverse) {
  // The resting history does not stop a run that asks for free flight only ...
  const StopCriteria flight_only(scene_with({BodyMotion::vertical}, false, true));
  StopCriteria::State s = flight_only.initial_state();
  EXPECT_EQ(fire_step(flight_only, s, {[](int i) { return impact_then_rest(i, 200); }}, 2000), -1);
  // ... and a body whose force stays away from its weight is not at rest, whatever its speed.
  const StopCriteria rest_only(scene_with({BodyMotion::vertical}, true, false));
  s = rest_only.initial_state();
  EXPECT_EQ(fire_step(rest_only, s, {[](int i) { return i < 100 ? body(-1, 50 * kW, 0.1 - i * 1e-5) :
                                                                        body(0, 1.2 * kW, 0.1 - 100e-5); }}, 2000), -1);
}

/// A rebound: the body lands at 4 m/s and is pushed back up, 4 -> +1 m/s by step `leave`
/// (deepest where it turns, at 0.8 leave; force peak 80.5 W at step 20, still 0.5 W and more
/// until it leaves); from step `leave` on no force, rising freely against gravity from 1 m/s.
double rebound_depth(int k, int leave) { return 0.012 * std::sin(0.5 * M_PI * k / (0.8 * leave)); }

BodyDiagnostics rebound(int k, int leave) {
  const double z0 = 0.1;
  if (k < leave) {
    const double vz = -4.0 + 5.0 * k / leave;
    const double f = k < 20 ? 80 * kW * k / 20.0 : 80 * kW * (leave - k) / (leave - 20.0);
    return body(vz, f + 0.5 * kW, z0 - rebound_depth(k, leave));
  }
  const double t = (k - leave) * kDt;
  return body(1.0 - kG * t, 0.0, z0 - rebound_depth(leave, leave) + 1.0 * t - 0.5 * kG * t * t);
}

TEST(StopCriteria, FreeFlightAfterAReboundStopsOneWindowAfterTheBodyLeaves) {
  const StopCriteria c(scene_with({BodyMotion::vertical}, false, true));
  StopCriteria::State s = c.initial_state();
  const int leave = 200;
  const int k = fire_step(c, s, {[&](int i) { return rebound(i, leave); }}, 2000);
  EXPECT_EQ(k, leave + kWindowSteps);
  EXPECT_EQ(s.reason, "free_flight");
  EXPECT_EQ(s.bodies[0].flight_since_s, leave * kDt);
  EXPECT_TRUE(s.bodies[0].descended);
  EXPECT_NE(s.detail.find("pad0 in free flight after its rebound since impact time"), std::string::npos) << s.detail;
  // Over the whole history (to its apex, 0.1 s after leaving), nothing exceeds what the stop saw.
  double peak = -INFINITY, lowest = INFINITY;
  for (int i = 1; i <= leave + 800; ++i) {
    peak = std::max(peak, rebound(i, leave).force.z);
    lowest = std::min(lowest, rebound(i, leave).lowest_point_z);
  }
  EXPECT_EQ(s.bodies[0].peak_force_z_n, peak);
  EXPECT_EQ(s.bodies[0].lowest_z_m, lowest);
}

TEST(StopCriteria, FreeFlightNeedsARebound) {
  const StopCriteria c(scene_with({BodyMotion::vertical}, false, true));
  // Thrown up from the start without touching the soil: never.
  StopCriteria::State s = c.initial_state();
  EXPECT_EQ(fire_step(c, s, {[](int i) { return body(2.0 - kG * i * kDt, 0.0, 0.1 + 2.0 * i * kDt); }}, 1000), -1);
  // Falling freely onto the bed: never (moving down).
  s = c.initial_state();
  EXPECT_EQ(fire_step(c, s, {[](int i) { return body(-2.0 - kG * i * kDt, 0.0, 0.1 - 2.0 * i * kDt); }}, 1000), -1);
  // Moving up after moving down, but the soil never carried more than the weight: not a rebound.
  s = c.initial_state();
  EXPECT_EQ(fire_step(c, s, {[](int i) { return i < 50 ? body(-0.1, 0.9 * kW, 0.1) : body(0.1, 0.0, 0.1); }}, 1000),
            -1);
}

/// Hops: in each cycle of 30 steps the body rises freely for 12 steps (no force, moving up),
/// falls for 12 and is in contact for 6 (force 5 W): every flight up is shorter than the
/// window (40 steps), and the speed never stays below the rest speed.
BodyDiagnostics hop(int k, int up) {
  const int cycle = 2 * up + 6, i = k % cycle;
  if (i < up) return body(0.5 - 0.5 * i / up, 0.0, 0.1);
  if (i < 2 * up) return body(-0.5 * (i - up) / up, 0.0, 0.1);
  return body(-0.5 + 1.0 * (i - 2 * up) / 6.0, 5 * kW, 0.1 - 1e-4);
}

TEST(StopCriteria, ABouncingBodyDoesNotStop) {
  const StopCriteria c(scene_with({BodyMotion::vertical}, true, true));
  StopCriteria::State s = c.initial_state();
  // Each hop rises for 12 steps (1.5 ms), the window is 40 (4.9 ms): no stop in 10 000 steps.
  EXPECT_EQ(fire_step(c, s, {[](int i) { return hop(i, 12); }}, 10000), -1);
  EXPECT_FALSE(s.fired);
  // The same hops, rising for 45 steps each, last longer than the window: they stop.
  s = c.initial_state();
  EXPECT_GT(fire_step(c, s, {[](int i) { return hop(i, 45); }}, 10000), 0);
  EXPECT_EQ(s.reason, "free_flight");
}

TEST(StopCriteria, EachConditionHasItsOwnWindow) {
  Scene scene = scene_with({BodyMotion::vertical}, true, true);
  scene.run.stop_when.rest_window_s = 2 * kWindow;
  const StopCriteria c(scene);
  StopCriteria::State s = c.initial_state();
  EXPECT_EQ(fire_step(c, s, {[](int i) { return impact_then_rest(i, 200); }}, 2000), 200 + 2 * kWindowSteps);
  s = c.initial_state();
  EXPECT_EQ(fire_step(c, s, {[](int i) { return rebound(i, 200); }}, 2000), 200 + kWindowSteps);
}

TEST(StopCriteria, HeldBodiesDoNotCount) {
  // A fixed body (and a prescribed one) at rest on the soil, carrying exactly its weight: the
  // at-rest condition holds at every step, but their motion is imposed.
  for (BodyMotion m : {BodyMotion::fixed, BodyMotion::prescribed}) {
    const StopCriteria c(scene_with({m}, true, true));
    EXPECT_FALSE(c.active());
    EXPECT_FALSE(c.counted(0));
    StopCriteria::State s = c.initial_state();
    EXPECT_TRUE(c.rest_condition(0, body(0, kW, 0.1)));
    EXPECT_EQ(fire_step(c, s, {[](int) { return body(0, kW, 0.1); }}, 1000), -1);
  }
  // Beside a vertical body, a held one is left out: the vertical body alone decides.
  const StopCriteria c(scene_with({BodyMotion::fixed, BodyMotion::vertical}, true, false));
  EXPECT_TRUE(c.active());
  StopCriteria::State s = c.initial_state();
  const int k = fire_step(c, s, {[](int) { return body(0.3, 0.0, 0.2); },  // the fixed one: anything
                                 [](int i) { return impact_then_rest(i, 200); }},
                          2000);
  EXPECT_EQ(k, 200 + kWindowSteps);
  EXPECT_NE(s.detail.find("not counted, their motion imposed: pad0"), std::string::npos) << s.detail;
}

TEST(StopCriteria, EveryCountedBodyMustBeDone) {
  const StopCriteria c(scene_with({BodyMotion::vertical, BodyMotion::vertical}, true, true));
  StopCriteria::State s = c.initial_state();
  // One rests from step 200, the other leaves the soil at step 600: the stop waits for the second.
  const int k = fire_step(c, s, {[](int i) { return impact_then_rest(i, 200); },
                                 [](int i) { return rebound(i, 600); }},
                          3000);
  EXPECT_EQ(k, 600 + kWindowSteps);
  EXPECT_EQ(s.reason, "at_rest_and_free_flight");
  EXPECT_NE(s.detail.find("pad0 at rest"), std::string::npos) << s.detail;
  EXPECT_NE(s.detail.find("pad1 in free flight"), std::string::npos) << s.detail;
  // Two resting bodies: at_rest, at the later one's window.
  s = c.initial_state();
  EXPECT_EQ(fire_step(c, s, {[](int i) { return impact_then_rest(i, 200); },
                             [](int i) { return impact_then_rest(i, 300); }},
                      3000),
            300 + kWindowSteps);
  EXPECT_EQ(s.reason, "at_rest");
}

TEST(StopCriteria, ANewDeepestPointRestartsTheWindow) {
  const StopCriteria c(scene_with({BodyMotion::vertical}, true, false));
  // At rest by speed and force from step 200, but creeping down by 1 nm a step until step 500:
  // each new deepest point restarts the window, so the stop comes a window after the last.
  auto creep = [](int i) {
    BodyDiagnostics d = impact_then_rest(i, 200);
    if (i >= 200) d.lowest_point_z -= 1e-9 * (std::min(i, 500) - 199);
    return d;
  };
  StopCriteria::State s = c.initial_state();
  EXPECT_EQ(fire_step(c, s, {creep}, 2000), 500 + kWindowSteps);
  // A new peak force does the same (a second, harder knock at step 220, inside the window begun
  // at step 200; the knock's step itself breaks the rest condition, the window starts again at
  // step 221).
  auto knock = [](int i) { return i == 220 ? body(0.0, 200 * kW, 0.1 - 0.01) : impact_then_rest(i, 200); };
  s = c.initial_state();
  EXPECT_EQ(fire_step(c, s, {knock}, 2000), 221 + kWindowSteps);
}

TEST(StopCriteria, ASpinningFreeBodyIsNotAtRest) {
  const StopCriteria c(scene_with({BodyMotion::free}, true, false));
  BodyDiagnostics d = body(0.0, kW, 0.1);
  EXPECT_TRUE(c.rest_condition(0, d));
  // R = 0.083 / 2 + 0.15 = 0.1915 m for the default pad: 0.05 rad/s is 9.6 mm/s at the rim.
  d.angular_velocity = {0.05, 0, 0};
  EXPECT_FALSE(c.rest_condition(0, d));
  d.angular_velocity = {0.02, 0, 0};  // 3.8 mm/s
  EXPECT_TRUE(c.rest_condition(0, d));
}

TEST(StopCriteria, ThresholdsAreStrict) {
  const StopCriteria c(scene_with({BodyMotion::vertical}, true, true));
  EXPECT_TRUE(c.rest_condition(0, body(0.0049, 1.09 * kW, 0.1)));
  EXPECT_FALSE(c.rest_condition(0, body(0.0051, kW, 0.1)));
  EXPECT_FALSE(c.rest_condition(0, body(0.0, 1.11 * kW, 0.1)));
  EXPECT_FALSE(c.rest_condition(0, body(0.0, 0.89 * kW, 0.1)));
  StopCriteria::BodyState rebounded;
  rebounded.descended = true;
  rebounded.peak_force_z_n = 10 * kW;
  EXPECT_TRUE(c.flight_condition(0, body(0.1, 0.09 * kW, 0.1), rebounded));
  EXPECT_TRUE(c.flight_condition(0, body(0.1, -0.09 * kW, 0.1), rebounded));  // a pull counts as |F|
  EXPECT_FALSE(c.flight_condition(0, body(0.1, 0.11 * kW, 0.1), rebounded));
  EXPECT_FALSE(c.flight_condition(0, body(0.0, 0.0, 0.1), rebounded));  // not moving up
  BodyDiagnostics sideways = body(0.1, 0.0, 0.1);
  sideways.force = {0.11 * kW, 0, 0};  // |F|, not F_z alone
  EXPECT_FALSE(c.flight_condition(0, sideways, rebounded));
}

TEST(StopCriteria, OffOrWithoutGravityNeverStops) {
  StopCriteria::State s;
  const StopCriteria off(scene_with({BodyMotion::vertical}, false, false));
  EXPECT_FALSE(off.active());
  s = off.initial_state();
  EXPECT_EQ(fire_step(off, s, {[](int i) { return impact_then_rest(i, 200); }}, 2000), -1);
  Scene weightless = scene_with({BodyMotion::vertical}, true, true);
  weightless.numerics.gravity_m_s2 = 0;
  const StopCriteria no_g(weightless);
  EXPECT_FALSE(no_g.active());
}

TEST(StopCriteria, AStateSavedInsideTheWindowStopsAtTheSameStep) {
  const StopCriteria c(scene_with({BodyMotion::vertical, BodyMotion::fixed}, true, true));
  const std::vector<History> h = {[](int i) { return rebound(i, 200); }, [](int) { return body(0, 0, 0.2); }};
  StopCriteria::State whole = c.initial_state();
  const int want = fire_step(c, whole, h, 2000);
  ASSERT_EQ(want, 200 + kWindowSteps);
  for (int cut : {1, 150, 200, 201, 220, want - 1, want}) {
    StopCriteria::State first = c.initial_state();
    ASSERT_EQ(fire_step(c, first, h, cut), cut == want ? want : -1);
    StateRecord r;
    StopCriteria::save(first, r);
    StopCriteria::State again = StopCriteria::restore(r, 2);
    EXPECT_EQ(again.bodies[0].flying, first.bodies[0].flying);
    EXPECT_EQ(again.bodies[0].flight_since_s, first.bodies[0].flight_since_s);
    if (cut == want) {
      EXPECT_TRUE(again.fired);
      EXPECT_EQ(again.fired_step, want);
      EXPECT_EQ(again.detail, whole.detail);
      continue;
    }
    EXPECT_EQ(fire_step(c, again, h, 2000, cut + 1), want) << "continued after step " << cut;
    EXPECT_EQ(again.detail, whole.detail);
    EXPECT_EQ(again.fired_time_s, whole.fired_time_s);
  }
  // A record without the criteria (or for another body count) is refused by name.
  StateRecord empty;
  EXPECT_THROW(StopCriteria::restore(empty, 2), std::runtime_error);
  StateRecord r;
  StopCriteria::save(whole, r);
  EXPECT_THROW(StopCriteria::restore(r, 3), std::runtime_error);
}

}  // namespace
}  // namespace sph
