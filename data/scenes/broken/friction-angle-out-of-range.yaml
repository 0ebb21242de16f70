# Broken on purpose: material.friction_angle_deg = 90 (tan(phi) is infinite). Expected error:
# "material.friction_angle_deg: value 90 is out of range; allowed: 0 < friction_angle_deg < 90"
name: broken-friction-angle
material:
  friction_angle_deg: 90
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies:
  - name: footpad
run:
  end_time_s: 0.05
