# Coarse GPU version of the hemisphere drop of paper §2.2 (Fig. 1, Fig. 2), for
# data/studies/footpad-table3-coarse.yaml: a hemispherical-nosed body of radius 20 mm and mass
# 2 kg hits a bed of 0.4 x 0.4 x 0.2 m at 4 m/s.
# Sources: as data/scenes/paper/hemisphere-drop.yaml (radius, mass, velocity, bed: paper §2.2;
# shape: a cylinder of the same radius ending in a hemisphere, SPEC.md §2; TJ-1, paper Table 2,
# since the paper's Table 1 is missing from the text; 10 mm gap and 0.1 s chosen there).
# Chosen here: dp = 0.004 m (that scene: 0.002; the nose is 10 dp across): 0.5 M soil
# particles, about 4 700 steps. Not a converged result.
name: coarse-hemisphere-drop
numerics:
  particle_spacing_m: 0.004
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
