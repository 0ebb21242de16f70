# Broken on purpose: two footpads at the same height whose footprints overlap (axis distance
# 0.05 m < 0.083 m). Expected error: "bodies[1].position_xy_m: body 'pad-b' overlaps bodies[0] 'pad-a' ..."
name: broken-bodies-overlap
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.4, 0.4, 0.12]
bodies:
  - name: pad-a
    position_xy_m: [0.15, 0.2]
  - name: pad-b
    position_xy_m: [0.2, 0.2]
run:
  end_time_s: 0.05
