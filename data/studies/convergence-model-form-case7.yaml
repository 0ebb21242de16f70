# Issue 17 item 4: the particle-spacing ladder of the paper's case 7 (6 kg, 2 m/s) under each boundary
# treatment that holds a bed at rest and conserves energy (validation/MODEL-FORM.md §3):
# constitutive_points (the paper's), adami and dynamic_pressure, dp = 8, 5.66, 4, 2.83 and 2 mm
# (ratio sqrt 2), quarter domain (domain.symmetry: the case is axisymmetric), the early stop
# (run.stop_when: in free flight after the rebound, or at rest; else the paper's 0.15 s), on the
# GPU. Observed order, Richardson extrapolation and GCI of the peak axial force and the maximum
# penetration depth per treatment (verification/convergence/README.md). The bed is rounded to
# whole spacings at each level (bed_snap: nearest; at most 0.6 %, recorded per run).
#
#   bash scripts/gpu-studies.sh 560 data/studies/convergence-model-form-case7.yaml    # on the GPU machine
#   /usr/bin/python3 verification/convergence/converge.py data/studies/convergence-model-form-case7.yaml --no-run
#
# Cost (not measured): 4.0 M soil particles at dp = 2 mm (quarter), dt about 1.1e-5 s; case 2
# stops near 25 ms (about 2 300 steps, 1e10 particle-steps, about 1 min a treatment on one H100),
# case 7 may run to 0.15 s (13 600 steps, 5.4e10 particle-steps, about 5 min a treatment).
name: convergence-model-form-case7
description: >-
  Paper case 7 (6 kg, 2 m/s) at dp = 8, 5.66, 4, 2.83 and 2 mm, quarter domain with the early stop, under the
  constitutive_points, adami and dynamic_pressure boundary treatments: observed order,
  Richardson extrapolation and GCI of the peak axial force and the maximum penetration depth
  per treatment.
base_scene: data/scenes/paper/footpad-case7-v2-m6.0.yaml
engine: gpu
output_root: runs/convergence-model-form-case7
results_dir: validation/results/convergence-model-form-case7
quantities: [peak_axial_force_n, max_penetration_depth_m]
bed_snap: nearest
overrides:
  domain.symmetry: quarter
  run.end_time_s: 0.15
  run.stop_when: {free_flight: true, at_rest: true}
  run.snapshot_every_steps: 0      # initial and final snapshots only
ladders:
  - name: constitutive_points
    kind: particle_spacing
    values: [0.008, 0.0056568542, 0.004, 0.0028284271, 0.002]
    overrides:
      numerics.boundary_treatment: constitutive_points
  - name: adami
    kind: particle_spacing
    values: [0.008, 0.0056568542, 0.004, 0.0028284271, 0.002]
    overrides:
      numerics.boundary_treatment: adami
  - name: dynamic_pressure
    kind: particle_spacing
    values: [0.008, 0.0056568542, 0.004, 0.0028284271, 0.002]
    overrides:
      numerics.boundary_treatment: dynamic_pressure
reference:
  ladder: constitutive_points
