# Resolved scene: every key, defaults filled (key reference: data/scenes/README.md).
name: case5-v2-m3.0--dynamic_pressure
material:
  density_kg_m3: 1202.0
  youngs_modulus_pa: 3.0e+06
  poisson_ratio: 0.33
  friction_angle_deg: 40.0
  cohesion_pa: 700.0
  dilatancy_angle_deg: 0.0
  dp_matching: triaxial_compression
  constitutive_model: drucker_prager
numerics:
  particle_spacing_m: 0.01
  smoothing_length_ratio: 1.7
  kernel: hyperbolic
  cfl_number: 0.2
  force_time_step_factor: 1.0
  integrator: kick_drift_kick
  artificial_viscosity: {alpha: 0.1, beta: 0.0}
  artificial_stress: {epsilon: 0.3, exponent: 2.25}
  gravity_m_s2: 9.81
  neighbour_search: cell_list
  boundary_treatment: dynamic_pressure
  viscosity_sound_speed: p_wave
  boundary_repulsion: {strength_m2_s2: 0.0, range_dp: 1.0}
initial_state:
  stress: geostatic
  k0: jaky  # K0 = 0.357212
  settling: {duration_s: 0.0, damping_per_s: 200.0}
domain:
  bed_size_m: [0.6, 0.6, 0.35]
  wall_layers: auto  # resolves to 4
  symmetry: quarter
bodies:
  - name: footpad
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.15
    mass_kg: 3.0
    initial_gap_m: 0.01
    position_xy_m: [0.3, 0.3]
    velocity_m_s: [0.0, 0.0, -2.0]
    angular_velocity_rad_s: [0.0, 0.0, 0.0]
    motion: vertical
    particle_layers: auto  # resolves to 4
    pad_offsets_m: [[0.0, 0.0]]
run:
  end_time_s: 0.15
  timeseries_every_steps: 10
  snapshot_every_steps: 100
  max_steps: 0
  progress_every_seconds: 2
  checkpoint_every_steps: 0
  checkpoint_every_wall_seconds: 600.0
  checkpoints_kept: 2
  runaway_speed_m_s: 0.0  # resolves to 6281.08 m/s
  stop_when:
    at_rest: true
    free_flight: true
    rest_window_s: 0.02
    rest_speed_m_s: 0.005
    rest_force_ratio: 0.1
    flight_window_s: 0.005
    flight_force_ratio: 0.1
