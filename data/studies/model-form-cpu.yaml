# The model-form study of issue 17 (validation/MODEL-FORM.md) on the CPU: the seven footpad cases
# of the paper's Table 3 (data/scenes/paper/footpad-case*.yaml, the paper's 0.6 x 0.6 x 0.35 m
# bed) at dp = 10 mm (the paper's 2 mm: 5x coarser), in a quarter domain (domain.symmetry: the
# cases are axisymmetric; 60 x 60 cells across, even, and 35 deep) and stopped early once the pad
# is in free flight after its rebound or at rest (run.stop_when, as
# data/scenes/paper/footpad-case2-v4-m1.5-quarter.yaml; else at the paper's 0.15 s), each under
# the four boundary treatments of numerics.boundary_treatment (constitutive_points: the paper's,
# adami, mirror, dynamic_pressure): 28 runs; and case 2 also from a stress-free bed settled under
# gravity for 50 ms (initial_state.stress: zero) under each treatment: 4 more, 32 in all. Each
# case runs its derived scene runs/model-form-cpu/scenes/CASE.yaml (the base scene and the
# overrides below: validation/study/README.md, "Scene overrides"), named CASE--TREATMENT and
# CASE--TREATMENT--stress-zero.
#
# Theory: the Apollo Bekker set only. No plate-sinkage fit: at dp = 10 mm the plate's face is
# smeared over the 2 dp floor of the fit window and the curve is not rate-converged even at 8 mm
# (validation/study/README.md, "Measured rate check"), so a fitted set would not mean anything.
# Not converged either way (the CPU default at this dp is 18 % low on force and 60 % low on depth
# against dp = 2 mm, README.md): a comparison of model choices at one resolution, to be repeated
# at dp = 4 mm on the GPU.
#
#   /usr/bin/python3 validation/study/run_study.py data/studies/model-form-cpu.yaml --dry-run
#   /usr/bin/python3 validation/study/run_study.py data/studies/model-form-cpu.yaml --write-scenes
#   /usr/bin/python3 validation/study/run_study.py data/studies/model-form-cpu.yaml
#   /usr/bin/python3 validation/study/run_study.py data/studies/model-form-cpu.yaml --only case2-v4-m1.5--adami
#   /usr/bin/python3 validation/report/make_report.py data/studies/model-form-cpu.yaml
#
# Cost (CPU engine, 2 cores, 45 279 particles computed): measured with the gather pair loop
# (2.24e5 particle-steps/s, before commit 7fdb154): case 2 with constitutive points stops at
# 24.8 ms after 454 steps in 92 s (56 s with the symmetric pair loop, 3.68e5, README.md); every
# run of cases 1-7 stopped early (free flight, 22-39 ms; mirror 67 and 122 ms), and cases 3, 5
# and 6 under three treatments took 1.8-3.7 min a run (9 runs in 22 min, 2026-12-18, with other
# work on the machine); the 50 ms of settling add about 900 steps to each stress-zero run.
name: model-form-cpu
description: >-
  Issue 17's model-form study on the CPU: the seven Table 3 footpad cases at dp = 10 mm in a
  quarter domain with the early stop, under each of the four boundary treatments
  (constitutive_points, adami, mirror, dynamic_pressure), and case 2 also from a stress-free
  bed settled for 50 ms, against the two-stage theory with the Apollo Bekker set.
engine: cpu
output_root: runs/model-form-cpu
scene_overrides:                 # every case
  numerics.particle_spacing_m: 0.01
  domain.symmetry: quarter       # the part x > 0.3, y > 0.3 m; the outputs report the whole pad
  run.end_time_s: 0.15           # the paper's; the early stop usually comes first
  run.stop_when: {free_flight: true, at_rest: true}
  run.snapshot_every_steps: 100  # snapshots for analyze_run.py (crater, failure surface)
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
      - name: mirror
        scene_overrides: {numerics.boundary_treatment: mirror}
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
