# Broken on purpose: material.poisson_ratio is NaN. Expected error:
# "material.poisson_ratio: must be a finite number; got .nan"
name: broken-nan-value
material:
  poisson_ratio: .nan
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies:
  - name: footpad
run:
  end_time_s: 0.05
