# Validation case of paper §2.2 (Fig. 1, Fig. 2): a hemispherical-nosed rigid body of radius
# 20 mm and mass 2 kg hits a granular bed of 0.4 x 0.4 x 0.2 m at 4 m/s.
# Sources: radius, mass, velocity and bed size: paper §2.2. Shape: a cylinder of the same radius
# ending in a hemisphere (a solid hemisphere of radius 20 mm cannot weigh 2 kg; SPEC.md §2);
# the total height of 0.10 m is not in the paper (chosen here; it must exceed the penetration).
# Material: the paper's Table 1 (the granular material of this test) is missing from the text,
# so TJ-1 (paper Table 2, the defaults) is used, as SPEC.md §2 says. The paper is silent on the
# particle spacing and the initial gap: dp = 0.002 m as in the footpad model (paper §2.2) and a
# gap of 10 mm as for the footpad, both chosen here. End time 0.1 s: chosen here (not in the
# paper).
name: hemisphere-drop
numerics:
  particle_spacing_m: 0.002
domain:
  bed_size_m: [0.4, 0.4, 0.2]
bodies:
  - name: hemisphere
    shape: hemisphere_nosed
    diameter_m: 0.040
    height_m: 0.10
    mass_kg: 2.0
    initial_gap_m: 0.010
    velocity_m_s: [0, 0, -4]
    motion: vertical
run:
  end_time_s: 0.1
  timeseries_every_steps: 10
  snapshot_every_steps: 1000
