# Bed-size sensitivity of the paper's case 2 (the paper's Fig. 5a: soil sizes up to
# 0.7 x 0.7 x 0.35 m, "nearly identical" at 0.6 x 0.6 x 0.35 and 0.7 x 0.7 x 0.35), on the GPU:
# widths 0.4 - 0.7 m at the paper's depth 0.35 m, and depths 0.2 - 0.35 m at the paper's width
# 0.6 m, at dp = 4 mm (chosen: GPU-feasible; 7 runs of 0.05 s, measured: 14, 21, 29 s on one
# H200 for the 0.4, 0.5, 0.6 m widths, 38 s for 0.7 m and 17, 21, 25 s for the 0.2, 0.25, 0.3 m
# depths on one H100; the pad is 20.75 spacings across; dp = 4 mm is a level of convergence-spacing-paper.yaml, so the
# bed effect can be set against the spacing error there). 0.25 and 0.35 m are not whole numbers
# of 4 mm: they run as 0.252 and 0.348 m (bed_snap: nearest, recorded per run).
#   /usr/bin/python3 verification/convergence/converge.py data/studies/convergence-bed-size-paper.yaml
# No order here (no constant ratio): the value per bed and its change against the largest bed.
name: convergence-bed-size-paper
description: >-
  Paper case 2 (1.5 kg, 4 m/s) at dp = 4 mm on beds 0.4 - 0.7 m wide (0.35 m deep) and 0.2 -
  0.35 m deep (0.6 m wide): sensitivity of the peak axial force and the maximum penetration
  depth to the bed size (paper Fig. 5a).
base_scene: data/scenes/paper/footpad-case2-v4-m1.5.yaml
engine: gpu
output_root: runs/convergence-paper-case2   # shared: its 0.6 x 0.6 x 0.35 m bed is convergence-spacing-paper's dp-4mm
quantities: [peak_axial_force_n, max_penetration_depth_m]
overrides:
  numerics.particle_spacing_m: 0.004
  run.snapshot_every_steps: 0
  run.end_time_s: 0.05             # as convergence-spacing-paper.yaml (its header says why)
ladders:
  - name: width
    kind: bed_size
    values: [[0.4, 0.4, 0.35], [0.5, 0.5, 0.35], [0.6, 0.6, 0.35], [0.7, 0.7, 0.35]]
  - name: depth
    kind: bed_size
    values: [[0.6, 0.6, 0.2], [0.6, 0.6, 0.25], [0.6, 0.6, 0.3], [0.6, 0.6, 0.35]]
    reference: [0.6, 0.6, 0.35]
