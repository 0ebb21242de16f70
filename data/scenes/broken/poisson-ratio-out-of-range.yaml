# Broken on purpose: material.poisson_ratio = 0.5 (incompressible: K = E / (3 (1 - 2 nu)) is
# infinite, paper Eq. 4). Expected error:
# "material.poisson_ratio: value 0.5 is out of range; allowed: -1 < poisson_ratio < 0.5"
name: broken-poisson-ratio
material:
  poisson_ratio: 0.5
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies:
  - name: footpad
run:
  end_time_s: 0.05
