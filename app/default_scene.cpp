#include "default_scene.hpp"

namespace sph::app {

Scene builtin_default_scene(bool gpu, double available_bytes) {
  Scene s;  // every default is SPEC.md's (scene.hpp)
  s.name = "footpad-default";
  s.source_path = "<built-in>";
  BodyParams footpad;  // 83 mm cylinder, 1.5 kg, 4 m/s down, 10 mm gap (paper case 2)
  if (gpu && available_bytes > 8e9) {
    // The paper's full case 2: 0.6 x 0.6 x 0.35 m bed at dp = 2 mm, 0.15 s.
    s.numerics.particle_spacing_m = 0.002;
    s.domain.bed_size_m = {0.6, 0.6, 0.35};
    s.run.end_time_s = 0.15;
    s.run.snapshot_every_steps = 2000;
  } else {
    // A CPU-sized version: dp = 5 mm, 0.25 x 0.25 x 0.12 m bed, the first 50 ms
    // (the rapid-penetration stage and the first rebound of the paper's Fig. 8).
    s.numerics.particle_spacing_m = 0.005;
    s.domain.bed_size_m = {0.25, 0.25, 0.12};
    s.run.end_time_s = 0.05;
    s.run.snapshot_every_steps = 500;
    s.run.timeseries_every_steps = 5;
  }
  footpad.position_xy_m = {0.5 * s.domain.bed_size_m[0], 0.5 * s.domain.bed_size_m[1]};
  s.bodies.push_back(footpad);
  return s;
}

}  // namespace sph::app
