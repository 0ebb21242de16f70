# Derived scene of case 'case6-v2-m4.5--constitutive_points' of the study
# data/studies/model-form-cpu.yaml: the base scene data/scenes/paper/footpad-case6-v2-m4.5.yaml with
# the overrides numerics.particle_spacing_m=0.01, domain.symmetry=quarter, run.end_time_s=0.15,
# run.stop_when={free_flight: true, at_rest: true}, run.snapshot_every_steps=100,
# numerics.boundary_treatment=constitutive_points. Written by validation/study/run_study.py
# (validation/study/overrides.py); do not edit: it is rewritten from the study file.
name: case6-v2-m4.5--constitutive_points
material:
  density_kg_m3: 1202
  youngs_modulus_pa: 3000000.0
  poisson_ratio: 0.33
  friction_angle_deg: 40
  cohesion_pa: 700
numerics:
  particle_spacing_m: 0.01
  boundary_treatment: constitutive_points
domain:
  bed_size_m: [0.6, 0.6, 0.35]
  symmetry: quarter
bodies:
- name: footpad
  shape: cylinder
  diameter_m: 0.083
  height_m: 0.15
  mass_kg: 4.5
  initial_gap_m: 0.01
  velocity_m_s: [0, 0, -2]
  motion: vertical
run:
  end_time_s: 0.15
  timeseries_every_steps: 10
  snapshot_every_steps: 100
  stop_when:
    free_flight: true
    at_rest: true
