# Broken on purpose: two pads of one lander 0.05 m apart, less than their 0.083 m diameter.
name: broken-pads-overlap
numerics:
  particle_spacing_m: 0.01
domain:
  bed_size_m: [0.36, 0.36, 0.06]
bodies:
  - name: lander
    diameter_m: 0.083
    height_m: 0.04
    mass_kg: 3.0
    pad_offsets_m: [[-0.025, 0.0], [0.025, 0.0]]
run:
  end_time_s: 0.003
