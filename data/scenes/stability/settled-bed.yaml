# Settled bed, no body (verification/stability/stability.py bed): a soil bed at rest under
# gravity for 1 s of physical time after a short damped settling; its top layer must drift
# less than dp/10 and its largest speed stay below (dp/10)/(1 s) (verification/stability/
# README.md): 2 mm and 2 mm/s here.
# Sources of the values:
# - TJ-1 material (paper Table 2), SPEC.md section 1 numerics and the geostatic initial stress
#   with Jaky's K0 = 1 - sin(phi) (SPEC.md section 1, "Initial state"), all defaults;
# - settling: 0.05 s at the default damping 200 1/s (SPEC.md section 1 "optional damped
#   settling"; data/scenes/README.md): chosen, 10 damping times;
# - end_time_s 1.0: the issue's "at least 1 s";
# - dp 0.02 m and the 0.2 x 0.2 x 0.2 m bed (10 x 10 x 10 soil particles in 4 wall layers,
#   4536 particles): chosen so that the 9 400 steps run in a few minutes on two cores (at
#   dp 0.01 m, a 0.1 m bed of the same particle count takes twice the steps);
# - output: a time-series row every 10 steps (the largest speed over time), a snapshot every
#   500 steps (the drift of the top layer over time): chosen.
name: settled-bed
numerics:
  particle_spacing_m: 0.02
initial_state:
  settling: {duration_s: 0.05, damping_per_s: 200.0}
domain:
  bed_size_m: [0.2, 0.2, 0.2]
bodies: []
run:
  end_time_s: 1.0
  timeseries_every_steps: 10
  snapshot_every_steps: 500
