name: case2-quarter-dp10
numerics:
  particle_spacing_m: 0.01
domain:
  bed_size_m: [0.6, 0.6, 0.35]
  symmetry: quarter
bodies:
  - name: footpad
    diameter_m: 0.083
    height_m: 0.15
    mass_kg: 1.5
    initial_gap_m: 0.010
    velocity_m_s: [0, 0, -4]
    motion: vertical
run:
  end_time_s: 0.03
  timeseries_every_steps: 10
  snapshot_every_steps: 20
