# Smoothing-length ratio h/dp = 1.2, 1.3, 1.5, 1.7 (the default, SPEC.md §1), 2.0 for the paper's
# case 2, each at dp = 8, 5.66 and 4 mm (ratio sqrt 2), on the GPU: the value per h/dp at each
# spacing (sensitivity against h/dp = 1.7), and per h/dp an observed order and extrapolation
# over the three spacings. The artificial-stress exponent stays at the scene default 2.25 (the
# paper's n, which equals W(0)/W(dp) at h/dp = 1.7 only). 144 s measured on one H200 for the 12 runs not shared (15 runs of 0.05 s, of
# which the three at h/dp = 1.7 are shared with convergence-spacing-paper.yaml, whose header says
# why 0.05 s of the scene's 0.15 s is enough for the peak force and the maximum depth).
#   /usr/bin/python3 verification/convergence/converge.py data/studies/convergence-hdp.yaml
# Add 0.0028284271 to spacings for a fourth level (about 1 - 2.5 min per h/dp: the spacing
# ladder's 109 s at 2.83 mm scaled by each h/dp's measured 4 mm time against h/dp = 1.7's).
name: convergence-hdp
description: >-
  Paper case 2 (1.5 kg, 4 m/s) with h/dp = 1.2, 1.3, 1.5, 1.7, 2.0 at dp = 8, 5.66 and 4 mm:
  sensitivity to h/dp at each spacing and the spacing convergence of each h/dp.
base_scene: data/scenes/paper/footpad-case2-v4-m1.5.yaml
engine: gpu
output_root: runs/convergence-paper-case2
results_dir: benchmarks/results/convergence-hdp
quantities: [peak_axial_force_n, max_penetration_depth_m]
overrides:
  run.snapshot_every_steps: 0
  run.end_time_s: 0.05             # as convergence-spacing-paper.yaml (its header says why)
ladders:
  - name: hdp
    kind: smoothing_length_ratio
    values: [1.2, 1.3, 1.5, 1.7, 2.0]
    reference: 1.7
    spacings: [0.008, 0.0056568542, 0.004]
reference:
  ladder: hdp
  at: 1.7
