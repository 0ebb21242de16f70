# Speed check of bearing-quasistatic-dp10-v0.05.yaml at twice the speed (issue 17 item 3;
# validation/MODEL-FORM.md section 1, "Quasi-static bearing test"): does the model's strength
# match the Terzaghi / Vesic bearing capacity of a rigid circular footing
# (validation/study/bearing_capacity.py) before any dynamics enters?
# The paper's footpad (diameter 83 mm, paper section 2.2, Fig. 3) as a flat rigid plate,
# motion: prescribed, pushed down at a constant 0.1 m/s from resting on the bed (gap 0) to
# 15 mm sinkage (0.18 B; end time 0.015 m / 0.1 m/s = 0.15 s). TJ-1 and every numerics key at
# its default (paper Table 2, SPEC.md section 1), geostatic initial state, no settling; nothing
# damps the push (settling damping acts only before the release), so the rate terms are kept
# small by the speed: rho v^2 = 12 Pa and rho c_p v = 1202 x 60.8 x 0.1 = 7.3 kPa, 6 % of the
# ~100-130 kPa bearing pressure.
# Chosen here: dp = 10 mm (the CPU default's spacing: the pad is 8.3 dp across), pad height
# 50 mm (>= 4 dp, never buried), a quarter domain of a 0.8 x 0.8 x 0.25 m bed: walls 0.4 m =
# 4.8 B from the axis, floor 0.25 m = 3.0 B down. Prandtl's plane-strain mechanism at
# phi = 40 deg reaches 2.35 B deep (clear of the floor) and 8.5 B from the axis at the surface
# (the walls cut its outer passive wedge: MODEL-FORM.md says by how much this matters).
# 40 x 40 x 25 = 40 000 soil particles, 2 695 steps: 16 min on the 2 shared build-machine cores.
name: bearing-quasistatic-dp10-v0.1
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
