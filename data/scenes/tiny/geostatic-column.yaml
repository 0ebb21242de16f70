# Soil-only column at rest for the geostatic check of SPEC.md §4: sigma_v = rho0 g d
# (1179 Pa at d = 0.1 m for TJ-1) and sigma_h = K0 sigma_v with Jaky's K0 = 1 - sin(phi)
# (SPEC.md §1, "Initial state"). A laterally confined 8 x 8 x 40 particle column in walls;
# dp = 0.005 m, 0.01 s of physical time, chosen here for a test that runs in seconds.
name: geostatic-column
numerics:
  particle_spacing_m: 0.005
initial_state:
  k0: jaky
domain:
  bed_size_m: [0.04, 0.04, 0.2]
bodies: []
run:
  end_time_s: 0.01
  timeseries_every_steps: 10
  snapshot_every_steps: 0
