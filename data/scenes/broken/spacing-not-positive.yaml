# Broken on purpose: numerics.particle_spacing_m = 0. Expected error:
# "numerics.particle_spacing_m: value 0 is out of range; allowed: 0 < particle_spacing_m <= 1"
name: broken-spacing-not-positive
numerics:
  particle_spacing_m: 0
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies:
  - name: footpad
run:
  end_time_s: 0.05
