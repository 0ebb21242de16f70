# The model-form study of issue 17 (validation/MODEL-FORM.md) on the GPU at dp = 4 mm: the seven
# footpad cases of the paper's Table 3 (data/scenes/paper/footpad-case*.yaml, the paper's
# 0.6 x 0.6 x 0.35 m bed, 0.352 m deep here: a whole number of spacings) in a quarter domain (domain.symmetry: the cases are axisymmetric), with
# the early stop (run.stop_when: in free flight after the rebound, or at rest; else the paper's
# 0.15 s), under the three boundary treatments that hold a bed at rest and conserve energy
# (numerics.boundary_treatment: constitutive_points, the paper's; adami; dynamic_pressure; the
# mirror treatment is left out: MODEL-FORM.md §3 measures that it does not hold a bed at rest
# and creates energy), 21 runs; and case 2 also from a stress-free bed settled for 50 ms under
# each, 3 more, 24 in all. The CPU study at dp = 10 mm is data/studies/model-form-cpu.yaml; this
# one is the same comparison 2.5x finer, and the spacing ladder of the leading treatments is
# data/studies/convergence-model-form-case2.yaml and -case7.yaml.
#
#   bash scripts/gpu-study.sh data/studies/model-form-gpu.yaml          # on the GPU machine
#   tar xzf study-model-form-gpu.tar.gz -C runs/                        # back here
#   /usr/bin/python3 validation/study/run_study.py data/studies/model-form-gpu.yaml --no-runs --no-analysis
#   /usr/bin/python3 validation/analysis/treatment_table.py runs/model-form-gpu
#
# Cost (not yet measured): 0.49 M soil particles, dt about 2.2e-5 s (2.5x the 5.5e-5 s of
# dp = 10 mm), 1 100 steps to case 2's early stop and 6 800 to 0.15 s: 5e8-3.4e9 particle-steps a
# run, 5-30 s at the 1e8-2e8 particle-steps/s of one H100.
name: model-form-gpu
description: >-
  Issue 17's model-form study on the GPU: the seven Table 3 footpad cases at dp = 4 mm in a
  quarter domain with the early stop, under the constitutive_points, adami and
  dynamic_pressure boundary treatments, and case 2 also from a stress-free bed settled for
  50 ms, against the two-stage theory with the Apollo Bekker set.
engine: gpu
output_root: runs/model-form-gpu
scene_overrides:                 # every case
  numerics.particle_spacing_m: 0.004
  domain.bed_size_m: [0.6, 0.6, 0.352]  # 150 x 150 x 88 spacings (0.35 m is 87.5; +0.6 % depth)
  domain.symmetry: quarter       # the part x > 0.3, y > 0.3 m; the outputs report the whole pad
  run.end_time_s: 0.15           # the paper's; the early stop usually comes first
  run.stop_when: {free_flight: true, at_rest: true}
  run.snapshot_every_steps: 500  # a few snapshots for analyze_run.py (crater, failure surface)
cases:
  - name: case1-v2-m1.5
    scene: data/scenes/paper/footpad-case1-v2-m1.5.yaml
  - name: case2-v4-m1.5
    scene: data/scenes/paper/footpad-case2-v4-m1.5.yaml
  - name: case3-v6-m1.5
    scene: data/scenes/paper/footpad-case3-v6-m1.5.yaml
  - name: case4-v8-m1.5
    scene: data/scenes/paper/footpad-case4-v8-m1.5.yaml
  - name: case5-v2-m3.0
    scene: data/scenes/paper/footpad-case5-v2-m3.0.yaml
  - name: case6-v2-m4.5
    scene: data/scenes/paper/footpad-case6-v2-m4.5.yaml
  - name: case7-v2-m6.0
    scene: data/scenes/paper/footpad-case7-v2-m6.0.yaml
matrix:                          # every case x one variant of each axis
  axes:
    boundary:                    # issue 17 item 1: numerics.boundary_treatment
      - name: constitutive_points
        scene_overrides: {numerics.boundary_treatment: constitutive_points}
      - name: adami
        scene_overrides: {numerics.boundary_treatment: adami}
      - name: dynamic_pressure
        scene_overrides: {numerics.boundary_treatment: dynamic_pressure}
    initial_state:               # issue 17 item 2: how the bed was prepared
      - name: geostatic          # the scenes' own (SPEC section 1); adds nothing to the name
        suffix: ""
      - name: stress-zero        # no initial stress, 50 ms of damped settling under gravity
        cases: [case2-v4-m1.5]
        scene_overrides:
          initial_state.stress: zero
          initial_state.settling.duration_s: 0.05
theory:
  bekker_sets:
    - name: apollo
      file: data/theory/bekker-lunar-apollo.yaml
  use_scene_gap: false           # the theory's contact velocity is v0, as the paper's model
  curves:
    velocity_m_s: [1.0, 9.0]
    mass_kg: [1.0, 7.0]
    samples: 41
    reference_mass_kg: 1.5       # Table 3 cases 1-4 (by velocity, Fig. 8)
    reference_velocity_m_s: 2.0  # Table 3 cases 1, 5-7 (by mass, Fig. 9)
