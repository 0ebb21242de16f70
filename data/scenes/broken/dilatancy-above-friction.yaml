# Broken on purpose: the dilatancy angle (45 deg) exceeds the friction angle (40 deg). Expected
# error: "material.dilatancy_angle_deg: value 45 is out of range; allowed: 0 <= dilatancy_angle_deg <= 40 ..."
name: broken-dilatancy
material:
  friction_angle_deg: 40
  dilatancy_angle_deg: 45
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies: []
run:
  end_time_s: 0.05
