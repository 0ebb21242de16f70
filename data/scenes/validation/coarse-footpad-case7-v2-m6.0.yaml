# Coarse GPU version of the paper's case 7 (Table 3): footpad landing at 2 m/s with a mass of 6.0
# kg on TJ-1 regolith. For data/studies/footpad-table3-coarse.yaml: the whole footpad study in one
# device command. Sources: as data/scenes/paper/footpad-case7-v2-m6.0.yaml (footpad of paper §2.2,
# Fig. 3: diameter 83 mm; height 150 mm, SPEC.md §2; 10 mm air gap and bed 0.6 x 0.6 x 0.35 m,
# paper §2.2; TJ-1, paper Table 2; load of paper Table 3; 0.15 s, paper §2.2; numerics, SPEC.md
# §1). Chosen here: dp = 0.005 m (paper: 0.002; the pad is 16.6 dp across), so about 40x cheaper
# than the paper's run (2.5^3 fewer particles, 2.5x longer steps): 1.0 M soil particles. Not a
# converged result: data/studies/convergence-spacing-paper.yaml is the ladder (8 to 2 mm) that
# measures how far a spacing is from the extrapolated value.
name: coarse-footpad-case7-v2-m6.0
material:                      # TJ-1, paper Table 2 (also the defaults)
  density_kg_m3: 1202
  youngs_modulus_pa: 3.0e6
  poisson_ratio: 0.33
  friction_angle_deg: 40
  cohesion_pa: 700
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.6, 0.6, 0.35]
bodies:
  - name: footpad
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.15
    mass_kg: 6.0
    initial_gap_m: 0.010
    velocity_m_s: [0, 0, -2]
    motion: vertical
run:
  end_time_s: 0.15
  timeseries_every_steps: 10
  snapshot_every_steps: 1500
