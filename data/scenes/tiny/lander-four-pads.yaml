# Test-sized full lander: one rigid body with four footpads (bodies[].pad_offsets_m), 6 kg
# (1.5 kg a pad, the paper's Table 3 case 1 and 2 load per pad) at 4 m/s, vertical, on a
# 36 x 36 x 6 particle bed. Not a physical result: dp is far too coarse and the bed shallow.
# Pads: the paper's 83 mm footpad (paper §2.2, Fig. 3) = 8.3 dp, height 0.04 m, on a square of
# 0.2 m side centred on the bed; gap 2 mm; TJ-1 and SPEC.md §1 numerics by default.
name: lander-four-pads-tiny
numerics:
  particle_spacing_m: 0.01
domain:
  bed_size_m: [0.36, 0.36, 0.06]
bodies:
  - name: lander
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.04
    mass_kg: 6.0
    initial_gap_m: 0.002
    velocity_m_s: [0, 0, -4]
    motion: vertical
    pad_offsets_m: [[-0.1, -0.1], [0.1, -0.1], [-0.1, 0.1], [0.1, 0.1]]
run:
  end_time_s: 0.003
  timeseries_every_steps: 1
  snapshot_every_steps: 0
