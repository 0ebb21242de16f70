# CPU-sized version of the paper's validation drop (paper §2.2, Fig. 1): hemispherical-nosed
# body of radius 20 mm, 2 kg, 4 m/s, TJ-1 material (paper Table 1 is missing; SPEC.md §2).
# Chosen here: dp = 0.004 m, bed 0.2 x 0.2 x 0.1 m (paper: 0.4 x 0.4 x 0.2), 0.04 s of
# physical time, body height 0.10 m and gap 10 mm (the paper is silent on both).
# About 62 k soil particles; not a reproduction of the paper's figure.
name: hemisphere-drop-small
numerics:
  particle_spacing_m: 0.004
domain:
  bed_size_m: [0.2, 0.2, 0.1]
bodies:
  - name: hemisphere
    shape: hemisphere_nosed
    diameter_m: 0.040
    height_m: 0.10
    mass_kg: 2.0
    initial_gap_m: 0.010
    velocity_m_s: [0, 0, -4]
    motion: vertical
run:
  end_time_s: 0.04
  timeseries_every_steps: 5
  snapshot_every_steps: 500
