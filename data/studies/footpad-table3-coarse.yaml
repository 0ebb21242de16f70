# The footpad study of data/studies/footpad-table3.yaml on the paper's beds at 2.5x the paper's
# spacing (dp = 5 mm; the hemisphere drop at 4 mm): the seven Table 3 cases, the hemisphere drop
# and the plate sinkage of the Bekker fit (data/scenes/validation/coarse-*.yaml,
# plate-sinkage-coarse.yaml), sized for one device command (scripts/gpu-study.sh; measured on one
# H200: 6.5 min of runs, 36-38 s per footpad case). Not converged: a first full-chain look at
# the paper's cases on the paper's beds, whose floors are deep enough not to reflect the impact
# wave under the pad. Results: validation/results/footpad-table3-coarse/.
#   /usr/bin/python3 validation/study/run_study.py data/studies/footpad-table3-coarse.yaml
#   /usr/bin/python3 validation/report/make_report.py data/studies/footpad-table3-coarse.yaml
name: footpad-table3-coarse
description: >-
  The seven footpad cases of the paper's Table 3, the hemisphere drop and the plate sinkage on
  the paper's beds at dp = 5 mm (hemisphere 4 mm), against the two-stage theory with the Apollo Bekker set and with
  the set fitted to the SPH plate sinkage.
engine: auto
output_root: runs/footpad-table3-coarse
cases:
  - name: case1-v2-m1.5
    scene: data/scenes/validation/coarse-footpad-case1-v2-m1.5.yaml
  - name: case2-v4-m1.5
    scene: data/scenes/validation/coarse-footpad-case2-v4-m1.5.yaml
  - name: case3-v6-m1.5
    scene: data/scenes/validation/coarse-footpad-case3-v6-m1.5.yaml
  - name: case4-v8-m1.5
    scene: data/scenes/validation/coarse-footpad-case4-v8-m1.5.yaml
  - name: case5-v2-m3.0
    scene: data/scenes/validation/coarse-footpad-case5-v2-m3.0.yaml
  - name: case6-v2-m4.5
    scene: data/scenes/validation/coarse-footpad-case6-v2-m4.5.yaml
  - name: case7-v2-m6.0
    scene: data/scenes/validation/coarse-footpad-case7-v2-m6.0.yaml
  - name: hemisphere-drop
    scene: data/scenes/validation/coarse-hemisphere-drop.yaml
  - name: plate-sinkage
    scene: data/scenes/validation/plate-sinkage-coarse.yaml
theory:
  bekker_sets:
    - name: apollo
      file: data/theory/bekker-lunar-apollo.yaml
  fit:
    case: plate-sinkage
    min_depth_m: 0.010          # 2 dp; the contact transient ends by 5.8 mm (4 transits)
    min_depth_dp: 2
    transient_wave_transits: 4
    max_samples: 400
  use_scene_gap: false          # the theory's contact velocity is v0, as the paper's model
  curves:
    velocity_m_s: [1.0, 9.0]
    mass_kg: [1.0, 7.0]
    samples: 41
    reference_mass_kg: 1.5      # Table 3 cases 1-4 (by velocity, Fig. 8)
    reference_velocity_m_s: 2.0 # Table 3 cases 1, 5-7 (by mass, Fig. 9)
