# CPU-sized footpad impact: 2 m/s, 6.0 kg (the paper's Table 3 case 7) on a smaller, coarser bed,
# for the reference engine and quick studies; not a reproduction of the paper's numbers.
# Sources: footpad (diameter 83 mm, paper §2.2, Fig. 3; height 150 mm, SPEC.md §2; 10 mm gap,
# paper §2.2), TJ-1 material (paper Table 2, the defaults), numerics (SPEC.md §1 defaults).
# Chosen here: dp = 0.005 m (paper: 0.002), bed 0.25 x 0.25 x 0.12 m (paper: 0.6 x 0.6 x
# 0.35), 0.05 s of physical time (paper: 0.15 s). About 60 k soil particles.
name: footpad-v2-m6.0
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies:
  - name: footpad
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.15
    mass_kg: 6.0
    initial_gap_m: 0.010
    velocity_m_s: [0, 0, -2]
    motion: vertical
run:
  end_time_s: 0.05
  timeseries_every_steps: 5
  snapshot_every_steps: 500
