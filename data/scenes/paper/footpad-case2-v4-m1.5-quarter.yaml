# Paper case 2 (Table 3): footpad landing at 4 m/s with a mass of 1.5 kg on TJ-1 regolith.
# Sources: footpad model of paper §2.2 (Fig. 4: dp = 0.002 m, bed 0.6 x 0.6 x 0.35 m, pad
# 10 mm above the surface, 0.15 s of physical time); TJ-1 material of paper Table 2 (equal to
# the scene defaults, written out here); landing velocity and mass of paper Table 3. Footpad
# diameter 83 mm (paper §2.2, Fig. 3) and height 150 mm (not in the paper: SPEC.md §2 default).
# Numerics: the SPEC.md §1 defaults (h = 1.7 dp, hyperbolic kernel, ...).
# Full size: about 15.8 M soil particles; this quarter domain (domain.symmetry) computes 3.9 M of
# them and reports the whole footpad (docs/OUTPUTS.md). A GPU run.
name: footpad-case2-v4-m1.5-quarter
material:                      # TJ-1, paper Table 2 (also the defaults)
  density_kg_m3: 1202
  youngs_modulus_pa: 3.0e6
  poisson_ratio: 0.33
  friction_angle_deg: 40
  cohesion_pa: 700
numerics:
  particle_spacing_m: 0.002
domain:
  bed_size_m: [0.6, 0.6, 0.35]
  symmetry: quarter          # issue 16: the case is axisymmetric; the quarter x > 0.3, y > 0.3 is computed
bodies:
  - name: footpad
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.15
    mass_kg: 1.5
    initial_gap_m: 0.010
    velocity_m_s: [0, 0, -4]
    motion: vertical
run:
  end_time_s: 0.15
  timeseries_every_steps: 10
  snapshot_every_steps: 1000
  stop_when:                 # issue 16: stop once the pad is in free flight after its rebound or at rest
    free_flight: true
    at_rest: true
