# Particle-spacing convergence of the paper's case 2 (Table 3: 1.5 kg at 4 m/s; footpad model of
# §2.2, bed 0.6 x 0.6 x 0.35 m, 0.15 s) at dp = 8, 5.66, 4, 2.83, 2 mm (ratio sqrt 2; the paper
# itself compared 2 and 1 mm, Fig. 5b), on the GPU. Issue 5 parts 1 and 2:
#   /usr/bin/python3 verification/convergence/converge.py data/studies/convergence-spacing-paper.yaml
#   /usr/bin/python3 verification/convergence/converge.py cheapest data/studies/convergence-spacing-paper.yaml --tolerance 0.05
# Run length (chosen): 0.05 s of the scene's 0.15 s. The studied quantities are the peak axial
# force and the maximum penetration depth, not the final depth: in the 0.15 s runs at dp = 8,
# 5.66 and 4 mm (commit 1845b25; git show f55c61d:verification/convergence/results/convergence-spacing-paper/)
# the peak force comes at 3 ms, the maximum depth at 13 ms, and the pad leaves the soil by 25 ms,
# rebounding at up to 0.8 m/s; in free flight it cannot come back down before 2 x 0.8/9.81 =
# 0.16 s, so nothing after 0.05 s can change either maximum. The analysis flags a run whose body
# is still in contact at its end (then extend run.end_time_s).
# Cost measured on one H200 (verification/convergence/results/convergence-paper-case2/): 8 mm
# 2.5 s, 5.66 mm 8.0 s, 4 mm 28.8 s, 2.83 mm 109 s, 2 mm 424 s; the CFL ladder's two extra runs
# 166 s; the CPU run of the engine ladder (dp = 8 mm, 3.8e8 particle-steps) 2011 s on 2 cores;
# the precision ladder's float64 run (4 mm) 67 s on one H100. One ladder alone: --ladder spacing.
# The bed 0.35 m is not a whole number of 8, 5.66 or 2.83 mm spacings: each level's bed is
# rounded to whole spacings (bed_snap: nearest; at most 0.6 %, recorded per run).
# Output root shared with convergence-hdp.yaml and convergence-kernel.yaml: their dp = 8, 5.66
# and 4 mm runs at h/dp = 1.7 with the hyperbolic kernel are these runs.
name: convergence-spacing-paper
description: >-
  Paper case 2 (1.5 kg, 4 m/s) at dp = 8, 5.66, 4, 2.83 and 2 mm on the paper's bed: observed
  order, Richardson extrapolation and GCI of the peak axial force and the maximum penetration
  depth; a CFL ladder (0.2, 0.1, 0.05 at dp = 4 mm), the CPU float64 engine against the GPU
  float32 one (dp = 8 mm) and the GPU engine in float64 against float32 (dp = 4 mm) for the
  run-time/error Pareto front.
base_scene: data/scenes/paper/footpad-case2-v4-m1.5.yaml
engine: gpu
output_root: runs/convergence-paper-case2
results_dir: benchmarks/results/convergence-spacing-paper
quantities: [peak_axial_force_n, max_penetration_depth_m]
overrides:
  run.snapshot_every_steps: 0      # initial and final snapshots only (the paper scene: every 1000)
  run.end_time_s: 0.05             # see the header: both maxima come before 25 ms
ladders:
  - name: spacing
    kind: particle_spacing
    values: [0.008, 0.0056568542, 0.004, 0.0028284271, 0.002]
  - name: cfl
    kind: cfl_number
    description: Time-step refinement at dp = 4 mm (ratio 2); the default CFL number is 0.2.
    values: [0.2, 0.1, 0.05]
    overrides:
      numerics.particle_spacing_m: 0.004
  - name: engine
    kind: engine
    description: The CPU reference engine (float64) against the GPU engine (float32) at dp = 8 mm.
    values: [gpu, cpu]
    reference: cpu
    overrides:
      numerics.particle_spacing_m: 0.008
  - name: precision
    kind: precision
    description: The GPU engine in float64 against float32 at dp = 4 mm (about 1 min on one GPU).
    values: [float32, float64]
    overrides:
      numerics.particle_spacing_m: 0.004
reference:
  ladder: spacing
