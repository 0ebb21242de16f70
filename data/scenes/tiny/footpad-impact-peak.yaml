# The test-sized footpad impact of footpad-impact.yaml run to 6 ms, past both of its maxima: the
# axial force and the penetration depth peak at about 4.3 ms (measured with the CPU engine:
# 2108 N, 7.62 mm; the depth is 5.7 mm at the end), where footpad-impact.yaml stops at 4 ms,
# before them, so that its "peak" is its last step's. Tests that need a real peak (one with
# smaller values on both sides) use this one. Not a physical result: dp is far too coarse.
name: footpad-impact-peak-tiny
numerics:
  particle_spacing_m: 0.008
domain:
  bed_size_m: [0.16, 0.16, 0.08]
bodies:
  - name: footpad
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.05
    mass_kg: 1.5
    initial_gap_m: 0.002
    velocity_m_s: [0, 0, -4]
    motion: vertical
run:
  end_time_s: 0.006
  timeseries_every_steps: 1
  snapshot_every_steps: 0
