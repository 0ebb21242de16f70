#include "default_scene.hpp"

namespace sph::app {

Scene builtin_default_scene(bool gpu, double available_bytes) {
  Scene s;  // every default is SPEC.md's (scene.hpp)
  s.name = "footpad-default";
  s.source_path = "<built-in>";
  BodyParams footpad;  // 83 mm cylinder, 1.5 kg, 4 m/s down, 10 mm gap (paper case 2)
  // The paper's case 2 on its 0.6 x 0.6 x 0.35 m bed, in a quarter domain (the case is
  // axisymmetric; the whole footpad is reported), stopped once the pad is in free flight after
  // its rebound or at rest (run.stop_when), else at the paper's 0.15 s.
  s.domain.bed_size_m = {0.6, 0.6, 0.35};
  s.domain.symmetry = DomainSymmetry::quarter;
  s.run.end_time_s = 0.15;
  s.run.stop_when.free_flight = true;
  s.run.stop_when.at_rest = true;
  if (gpu && available_bytes > 4e9) {
    // The paper's resolution, dp = 2 mm: 4.26 M particles computed.
    s.numerics.particle_spacing_m = 0.002;
    s.run.snapshot_every_steps = 1000;
  } else {
    // dp = 10 mm (the coarsest the 83 mm pad allows with a whole, even number of spacings on
    // the bed): 45 279 particles, minutes on two cores (README.md gives how far it is from
    // the paper's resolution).
    s.numerics.particle_spacing_m = 0.01;
    s.run.snapshot_every_steps = 100;
  }
  footpad.position_xy_m = {0.5 * s.domain.bed_size_m[0], 0.5 * s.domain.bed_size_m[1]};
  s.bodies.push_back(footpad);
  return s;
}

}  // namespace sph::app
