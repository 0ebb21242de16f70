# Rate check of bearing-quasistatic-dp10-v0.05.yaml at half its speed (issue 17 item 3;
# validation/MODEL-FORM.md section 1, "Quasi-static bearing test"): the same plate pushed at
# 0.025 m/s, to 5 mm sinkage only (0.06 B; end time 0.005 m / 0.025 m/s = 0.2 s), so that it
# fits beside the other runs on 2 cores: it checks the 0.05 m/s curve over 0-5 mm.
# rho v^2 = 0.75 Pa, rho c_p v = 1202 x 60.8 x 0.025 = 1.8 kPa. Everything else as the 0.05 m/s
# scene: TJ-1, SPEC numerics, geostatic start, no settling, no damping during the push; dp
# 10 mm, quarter domain of a 0.8 x 0.8 x 0.25 m bed. ~3 600 steps, about 23 min on 2 cores.
name: bearing-quasistatic-dp10-v0.025
numerics:
  particle_spacing_m: 0.010
domain:
  bed_size_m: [0.8, 0.8, 0.25]
  symmetry: quarter
bodies:
  - name: plate
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.05
    mass_kg: 1.5
    initial_gap_m: 0.0
    velocity_m_s: [0, 0, -0.025]
    motion: prescribed
run:
  end_time_s: 0.2
  timeseries_every_steps: 10
  snapshot_every_steps: 0
