# Broken on purpose, several times; every problem must be reported, in file order:
#   material.poison_ratio        unknown key (did you mean 'poisson_ratio'?)
#   material.cohesion_pa         -5 is out of range [0, 1e9]
#   numerics.kernel              unknown value 'hyperbolik' (did you mean 'hyperbolic'?)
#   domain.bed_size_m[2]         string, not a number
#   bodies[0].mass_kg            -1 is out of range (0, 1e6]
#   bodies[0].shape              unknown value 'cube'
#   run.end_time_s               required key missing
name: broken-several-errors
material:
  poison_ratio: 0.3
  cohesion_pa: -5
numerics:
  particle_spacing_m: 0.005
  kernel: hyperbolik
domain:
  bed_size_m: [0.25, 0.25, deep]
bodies:
  - name: footpad
    mass_kg: -1
    shape: cube
run:
  timeseries_every_steps: 5
