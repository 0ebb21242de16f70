# Broken on purpose: numerics.particle_spacing_m, which has no default, is missing. Expected error:
# "numerics.particle_spacing_m: required key missing"
name: broken-missing-required-key
numerics:
  smoothing_length_ratio: 1.7
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies:
  - name: footpad
run:
  end_time_s: 0.05
