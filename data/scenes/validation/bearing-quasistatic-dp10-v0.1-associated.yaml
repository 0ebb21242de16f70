# Diagnostic of bearing-quasistatic-dp10-v0.1.yaml (issue 17 item 3; validation/MODEL-FORM.md
# section 1, "Quasi-static bearing test"): the same plate at 0.1 m/s with associated flow,
# dilatancy angle psi = phi = 40 deg instead of the default psi = 0 (SPEC.md section 1). Terzaghi
# and Vesic assume an associated (normality) Mohr-Coulomb soil; this run asks how much of the
# difference between the model and the theory is the model's non-associated flow. Not a
# proposed default: a test of the theory's assumption. Everything else as the v0.1 scene:
# TJ-1, SPEC numerics, geostatic start, no settling, no damping during the push; dp 10 mm,
# quarter domain of a 0.8 x 0.8 x 0.25 m bed, from gap 0 to 15 mm sinkage (0.15 s).
name: bearing-quasistatic-dp10-v0.1-associated
material:
  dilatancy_angle_deg: 40.0
numerics:
  particle_spacing_m: 0.010
domain:
  bed_size_m: [0.8, 0.8, 0.25]
  symmetry: quarter
bodies:
  - name: plate
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.05
    mass_kg: 1.5
    initial_gap_m: 0.0
    velocity_m_s: [0, 0, -0.1]
    motion: prescribed
run:
  end_time_s: 0.15
  timeseries_every_steps: 10
  snapshot_every_steps: 0
