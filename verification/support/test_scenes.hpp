#pragma once
// Small scenes built in code for engine tests (no YAML needed). Every value not set here is
// the SPEC.md default of scene.hpp.
#include <cmath>

#include "sph/scene/scene.hpp"

namespace sph::test {

/// A soil-only box: bed (lx, ly, lz) at spacing dp (each side rounded to a whole number of
/// spacings, as validation requires), no bodies.
inline Scene soil_box(double lx, double ly, double lz, double dp, double gravity = 9.81) {
  auto whole = [dp](double l) { return std::round(l / dp) * dp; };
  lx = whole(lx);
  ly = whole(ly);
  lz = whole(lz);
  Scene s;
  s.name = "test-soil-box";
  s.source_path = "<test>";
  s.numerics.particle_spacing_m = dp;
  s.numerics.gravity_m_s2 = gravity;
  s.domain.bed_size_m = {lx, ly, lz};
  s.run.end_time_s = 1.0;
  return s;
}

/// A small footpad impact: cylinder of diameter d above a bed, moving at velocity v.
inline Scene small_impact(double dp, double diameter, BodyMotion motion, std::array<double, 3> velocity) {
  Scene s = soil_box(0.1, 0.1, 0.05, dp);
  s.name = "test-small-impact";
  BodyParams b;
  b.name = "pad";
  b.diameter_m = diameter;
  b.height_m = 0.03;
  b.mass_kg = 0.5;
  b.initial_gap_m = 0.001;
  b.position_xy_m = {0.05, 0.05};
  b.velocity_m_s = velocity;
  b.motion = motion;
  s.bodies.push_back(b);
  return s;
}

/// The GPU comparison impact (issue 3: at least 50 000 particles): the default footpad at
/// 4 m/s, 0.5 mm above a 0.2 x 0.2 x 0.08 m bed at dp = 4 mm.
inline Scene gpu_comparison_impact() {
  Scene s = soil_box(0.2, 0.2, 0.08, 0.004);
  s.name = "gpu-vs-cpu";
  BodyParams pad;
  pad.name = "pad";
  pad.height_m = 0.05;
  pad.initial_gap_m = 0.0005;
  pad.position_xy_m = {0.1, 0.1};
  pad.velocity_m_s = {0.0, 0.0, -4.0};
  s.bodies.push_back(pad);
  return s;
}

}  // namespace sph::test
