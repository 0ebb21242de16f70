# CPU-sized full lander: one rigid body with four footpads (bodies[].pad_offsets_m) on a
# 0.5 x 0.5 x 0.1 m bed at dp = 10 mm. 6 kg in all (1.5 kg a pad, the paper's per-footpad load of
# Table 3 cases 1-4) at 4 m/s (case 2), vertical motion (free: 6 DOF works too). Pads: the paper's
# 83 mm footpad (paper §2.2) = 8.3 dp, height 0.05 m, on a square of 0.3 m side centred on the
# bed (a 1/6-scale lander's leg span is not in the paper: chosen here). Coarse: a demonstration
# of a distributed multi-pad run (mpirun -np 2 sph-mpi run ...), not a converged case.
name: lander-four-pads
numerics:
  particle_spacing_m: 0.01
domain:
  bed_size_m: [0.5, 0.5, 0.1]
bodies:
  - name: lander
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.05
    mass_kg: 6.0
    initial_gap_m: 0.005
    velocity_m_s: [0, 0, -4]
    motion: vertical
    pad_offsets_m: [[-0.15, -0.15], [0.15, -0.15], [-0.15, 0.15], [0.15, 0.15]]
run:
  end_time_s: 0.02
  timeseries_every_steps: 5
  snapshot_every_steps: 100
