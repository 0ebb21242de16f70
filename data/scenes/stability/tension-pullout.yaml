# Cohesive soil in tension (verification/stability/stability.py tension): a flat pad resting
# on a cohesive bed (gap 0) is pulled straight up at a prescribed speed; the soil under it
# is stretched to its tension cut-off and the tensile instability of SPH shows as particles
# clumping in pairs. The tool runs this scene with the artificial stress of paper Eqs.
# (19)-(20) on (epsilon 0.3) and off (epsilon 0) and measures the clumping (fraction of soil
# particles whose nearest neighbour is closer than dp/2, smallest pair distance).
# Sources of the values:
# - cohesion_pa 20000: chosen ("tens of kPa", the issue): the tension cut-off (Bui et al.
#   2008, SPEC.md section 1) then sits at I1 = k_c/alpha_phi = 71.5 kPa, a tensile mean
#   stress of 23.8 kPa, 40 times the geostatic stress at the floor (590 Pa); TJ-1's 700 Pa
#   would allow only 0.83 kPa;
# - other material values: TJ-1 (paper Table 2); numerics SPEC.md section 1 (artificial
#   stress epsilon 0.3, n = 2.25; the tool sets epsilon);
# - pad: diameter 0.05 m (10 dp; the loader needs >= 8 dp), height 0.02 m (4 dp, the
#   loader's minimum), mass 0.5 kg (irrelevant for prescribed motion), gap 0 (in contact),
#   pulled up at 0.5 m/s (motion: prescribed, data/scenes/README.md): chosen; 0.5 m/s is 0.8 %
#   of c_s, a slow pull, and lifts the pad 12.5 mm (2.5 dp) in the 25 ms;
# - dp 0.005 m, bed 0.1 x 0.1 x 0.05 m (20 x 20 x 10 soil particles): chosen for CPU time;
# - snapshots every 200 steps (the clumping over time): chosen.
name: tension-pullout
material:
  cohesion_pa: 20000
numerics:
  particle_spacing_m: 0.005
  artificial_stress: {epsilon: 0.3, exponent: 2.25}
domain:
  bed_size_m: [0.1, 0.1, 0.05]
bodies:
  - name: pad
    shape: cylinder
    diameter_m: 0.05
    height_m: 0.02
    mass_kg: 0.5
    initial_gap_m: 0.0
    velocity_m_s: [0, 0, 0.5]
    motion: prescribed
run:
  end_time_s: 0.025
  timeseries_every_steps: 10
  snapshot_every_steps: 200
