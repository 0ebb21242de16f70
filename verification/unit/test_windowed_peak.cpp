// The peak of the axial force's trailing moving average (sph/run/windowed_peak.hpp, issue 17
// item 2) on signals whose averages are known in closed form, and its save and restore.
#include <gtest/gtest.h>

#include "sph/run/windowed_peak.hpp"

namespace {

constexpr double kRoundOff = 1e-12;  // relative: a few hundred additions of doubles

TEST(WindowedPeak, AConstantSignalAveragesToItselfOnceTheWindowIsFull) {
  sph::WindowedPeak p(1e-3);
  const double dt = 1e-5;
  for (int k = 0; k < 300; ++k) p.add(k * dt, (k + 1) * dt, 42.0);
  EXPECT_NEAR(p.peak(), 42.0, 42.0 * kRoundOff);
  EXPECT_GE(p.peak_time(), 1e-3 - 0.5 * dt) << "not before the window is full (later ones differ by round-off)";
}

TEST(WindowedPeak, AShortSpikeIsCutByTheRatioOfItsLengthToTheWindow) {
  // 100 N for 0.2 ms on a 0 background: the 0.5 ms average peaks at 100 x 0.2 / 0.5 = 40 N and
  // the 1 ms one at 20 N; unequal steps.
  sph::WindowedPeak half(5e-4), one(1e-3);
  double t = 0;
  const double steps[] = {3e-5, 1e-5, 2e-5};
  for (int k = 0; t < 3e-3; ++k) {
    const double dt = steps[k % 3];
    const double f = t >= 1e-3 - 1e-15 && t + dt <= 1.2e-3 + 1e-15 ? 100.0 : 0.0;
    half.add(t, t + dt, f);
    one.add(t, t + dt, f);
    t += dt;
  }
  EXPECT_NEAR(half.peak(), 40.0, 40.0 * 1e-9);
  EXPECT_NEAR(one.peak(), 20.0, 20.0 * 1e-9);
}

TEST(WindowedPeak, ARestoredPeakContinuesBitForBit) {
  sph::WindowedPeak straight(5e-4), first(5e-4);
  auto f = [](int k) { return 50.0 + 30.0 * ((k * 7919) % 13) / 13.0; };
  const double dt = 1.3e-5;
  for (int k = 0; k < 100; ++k) {
    straight.add(k * dt, (k + 1) * dt, f(k));
    first.add(k * dt, (k + 1) * dt, f(k));
  }
  sph::StateRecord r;
  first.save(r, "p");
  sph::WindowedPeak second = sph::WindowedPeak::restore(r, "p");
  for (int k = 100; k < 200; ++k) {
    straight.add(k * dt, (k + 1) * dt, f(k));
    second.add(k * dt, (k + 1) * dt, f(k));
  }
  EXPECT_EQ(second.peak(), straight.peak());
  EXPECT_EQ(second.peak_time(), straight.peak_time());
}

}  // namespace
