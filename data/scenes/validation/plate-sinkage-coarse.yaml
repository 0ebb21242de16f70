# Coarse GPU version of plate-sinkage-paper.yaml, for data/studies/footpad-table3-coarse.yaml:
# the Bekker fit (k_eq = k_c/b + k_phi, n) of the coarse footpad study, on the same bed and at
# the same spacing as its impact cases (coarse-footpad-case*.yaml), so that the fitted law and
# the impacts share their resolution. The paper's footpad (diameter 83 mm, paper §2.2, Fig. 3;
# height 150 mm, SPEC.md §2), motion: prescribed, pushed down at 0.25 m/s from a 1 mm gap to
# 0.10 m sinkage (end time 0.404 s); bed 0.6 x 0.6 x 0.35 m and TJ-1 as paper §2.2, Table 2.
# Why 0.25 m/s: plate-sinkage-paper.yaml and validation/study/README.md, "Plate speed".
# Chosen here: dp = 0.005 m (paper: 0.002). 1.0 M soil particles, about 15 000 steps.
name: plate-sinkage-coarse
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.6, 0.6, 0.35]
bodies:
  - name: footpad
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.15
    mass_kg: 1.5
    initial_gap_m: 0.001
    velocity_m_s: [0, 0, -0.25]
    motion: prescribed
run:
  end_time_s: 0.404
  timeseries_every_steps: 10
  snapshot_every_steps: 10000
