# Scene 'case2-v4-m1.5--constitutive_points--repulsion-16': the derived scene of case
# 'case2-v4-m1.5--constitutive_points' of data/studies/model-form-cpu.yaml (the base scene
# data/scenes/paper/footpad-case2-v4-m1.5.yaml with the overrides numerics.particle_spacing_m=0.01,
# domain.symmetry=quarter, run.end_time_s=0.15, run.stop_when={free_flight: true, at_rest: true},
# run.snapshot_every_steps=100, numerics.boundary_treatment=constitutive_points), copied by hand with
# the repulsive layer on: numerics.boundary_repulsion = {strength_m2_s2: 16.0, range_dp: 1.0}
# (D = v0^2 = (4 m/s)^2, Bui et al. 2008; r0 = dp). Run by
#   build/app/sph run <this file> -o <run dir> --engine cpu -q
name: case2-v4-m1.5--constitutive_points--repulsion-16
material:
  density_kg_m3: 1202
  youngs_modulus_pa: 3000000.0
  poisson_ratio: 0.33
  friction_angle_deg: 40
  cohesion_pa: 700
numerics:
  particle_spacing_m: 0.01
  boundary_treatment: constitutive_points
  boundary_repulsion:
    strength_m2_s2: 16.0
    range_dp: 1.0
domain:
  bed_size_m: [0.6, 0.6, 0.35]
  symmetry: quarter
bodies:
- name: footpad
  shape: cylinder
  diameter_m: 0.083
  height_m: 0.15
  mass_kg: 1.5
  initial_gap_m: 0.01
  velocity_m_s: [0, 0, -4]
  motion: vertical
run:
  end_time_s: 0.15
  timeseries_every_steps: 10
  snapshot_every_steps: 100
  stop_when:
    free_flight: true
    at_rest: true
