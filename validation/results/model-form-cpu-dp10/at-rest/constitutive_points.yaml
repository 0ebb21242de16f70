# At-rest check of boundary_treatment constitutive_points (validation/MODEL-FORM.md section 3): the tiny footpad scene
# with the body 0.2 m above the bed and 20 ms of run: the bed must stay at rest. Derived from
# data/scenes/tiny/footpad-impact.yaml (its comment follows).
# Test-sized footpad impact for the engine tests (seconds on one core): 1.5 kg at 4 m/s (the
# paper's Table 3 case 2 load) on a 20 x 20 x 10 particle bed. Not a physical result: dp is far
# too coarse. Footpad diameter 83 mm (paper §2.2, Fig. 3) = 10.4 dp, just above the 8 dp
# minimum; height 0.05 m and gap 2 mm chosen here to keep the run short; TJ-1 material
# (paper Table 2) and SPEC.md §1 numerics by default.
name: at-rest-constitutive_points
numerics:
  particle_spacing_m: 0.008
  boundary_treatment: constitutive_points
domain:
  bed_size_m: [0.16, 0.16, 0.08]
bodies:
  - name: footpad
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.05
    mass_kg: 1.5
    initial_gap_m: 0.2
    velocity_m_s: [0, 0, -4]
    motion: vertical
run:
  end_time_s: 0.02
  timeseries_every_steps: 20
  snapshot_every_steps: 0
