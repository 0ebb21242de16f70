# Base scene of the CFL sweep (verification/stability/stability.py cfl): a short, coarse
# footpad impact on which numerics.cfl_number (and numerics.integrator) are varied; every
# other value is the same at every level of the sweep.
# Sources of the values:
# - footpad: diameter 0.083 m (paper section 2.2, Fig. 3), 1.5 kg at 4 m/s (paper Table 3,
#   case 2), vertical motion (SPEC.md section 1, the paper's case);
# - height 0.05 m, gap 0.002 m, dp 8 mm (the pad spans 10.4 dp, above the loader's 8 dp) and
#   the 0.16 x 0.16 x 0.08 m bed: chosen, the values of data/scenes/tiny/footpad-impact.yaml
#   (a test-sized impact, not a physical result: dp is far too coarse and the floor is close);
# - TJ-1 material (paper Table 2) and SPEC.md section 1 numerics by default (h = 1.7 dp,
#   hyperbolic kernel, artificial viscosity 0.1/0, artificial stress 0.3/2.25);
# - end_time_s 0.02: chosen; the peak force comes at about 4.3 ms and the pad rebounds by
#   about 10 ms, so the sweep covers the impact, the rebound and 10 ms of free ringing:
#   95 steps at C = 1, 470 at the default C = 0.2;
# - timeseries every step (the time step of every step is compared with the CFL limit);
#   only the initial and final snapshots (the particle disorder is measured on the final one).
name: cfl-impact
numerics:
  particle_spacing_m: 0.008
domain:
  bed_size_m: [0.16, 0.16, 0.08]
bodies:
  - name: footpad
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.05
    mass_kg: 1.5
    initial_gap_m: 0.002
    velocity_m_s: [0, 0, -4]
    motion: vertical
run:
  end_time_s: 0.02
  timeseries_every_steps: 1
  snapshot_every_steps: 0
