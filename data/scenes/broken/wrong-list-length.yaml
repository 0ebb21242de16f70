# Broken on purpose: domain.bed_size_m has two numbers, not three (x, y, z). Expected error:
# "domain.bed_size_m: expected a list of 3 numbers [x, y, z], got 2 items"
name: broken-wrong-list-length
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25]
bodies: []
run:
  end_time_s: 0.05
