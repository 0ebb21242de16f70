# Broken on purpose: 2 wall layers of dp = 0.005 m are 0.01 m thick, less than the kernel
# support 2h = 2 * 1.7 * 0.005 = 0.017 m (SPEC.md §1, "Walls"). Expected error:
# "domain.wall_layers: value 2 does not fill the kernel support ...; allowed: 4 <= wall_layers <= 50, or auto"
name: broken-wall-layers
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12]
  wall_layers: 2
bodies: []
run:
  end_time_s: 0.05
