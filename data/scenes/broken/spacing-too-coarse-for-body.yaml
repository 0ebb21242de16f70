# Broken on purpose: dp = 0.02 m is too coarse for the 83 mm footpad, which needs
# diameter_m >= 8 dp (0.16 m here). Expected error:
# "numerics.particle_spacing_m: value 0.02 is too coarse for bodies[0] 'footpad' ...; allowed:
#  0 < particle_spacing_m <= min(diameter_m/8, height_m/4) = 0.010375"
name: broken-spacing-too-coarse
numerics:
  particle_spacing_m: 0.02
domain:
  bed_size_m: [0.4, 0.4, 0.2]
bodies:
  - name: footpad
    diameter_m: 0.083
    height_m: 0.15
run:
  end_time_s: 0.05
