# Kernel: the paper's hyperbolic kernel (Eq. 17, the default), the cubic spline and Wendland C2
# (SPEC.md §1) for the paper's case 2, each at dp = 8, 5.66 and 4 mm, on the GPU: the value per
# kernel at each spacing (against the hyperbolic kernel) and per kernel an observed order and
# extrapolation over the three spacings. h/dp = 1.7 for all three (the scene default). 86 s
# measured on one H200 for the 6 runs not shared (9 runs of 0.05 s, the three hyperbolic ones shared with
# convergence-spacing-paper.yaml, whose header says why 0.05 s of the scene's 0.15 s is enough).
#   /usr/bin/python3 verification/convergence/converge.py data/studies/convergence-kernel.yaml
name: convergence-kernel
description: >-
  Paper case 2 (1.5 kg, 4 m/s) with the hyperbolic, cubic-spline and Wendland C2 kernels at
  dp = 8, 5.66 and 4 mm: sensitivity to the kernel and the spacing convergence of each.
base_scene: data/scenes/paper/footpad-case2-v4-m1.5.yaml
engine: gpu
output_root: runs/convergence-paper-case2
results_dir: benchmarks/results/convergence-kernel
quantities: [peak_axial_force_n, max_penetration_depth_m]
overrides:
  run.snapshot_every_steps: 0
  run.end_time_s: 0.05             # as convergence-spacing-paper.yaml (its header says why)
ladders:
  - name: kernel
    kind: kernel
    values: [hyperbolic, cubic_spline, wendland_c2]
    reference: hyperbolic
    spacings: [0.008, 0.0056568542, 0.004]
reference:
  ladder: kernel
  at: hyperbolic
