# Broken on purpose: the footpad (diameter 0.083 m) at x = 0.02 m hangs over the bed's edge.
# Expected error: "bodies[0].position_xy_m: body 'footpad' at [0.02, 0.125] ... is not inside the
# bed [0, 0.25] x [0, 0.25]; allowed: 0.0415 <= x <= 0.2085 and 0.0415 <= y <= 0.2085"
name: broken-body-outside-bed
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies:
  - name: footpad
    diameter_m: 0.083
    position_xy_m: [0.02, 0.125]
run:
  end_time_s: 0.05
