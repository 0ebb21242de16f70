# Coarse footpad impact at 16 m/s with 1.5 kg (verification/stability/stability.py impact): the
# issue asks for impacts up to 16 m/s and 10 kg to complete without a watchdog stop and with
# the energy balance within its bound (verification/stability/README.md).
# Sources of the values:
# - footpad: diameter 0.083 m (paper section 2.2, Fig. 3), vertical motion and gap 0.002 m as
#   data/scenes/tiny/footpad-impact.yaml; mass 1.5 kg and speed 16 m/s: the issue's range (the
#   paper's Table 3 goes to 8 m/s and 6 kg); height 0.2 m: chosen, taller than the deepest
#   penetration of the three impact scenes (180 mm at 16 m/s with 10 kg);
# - dp 0.01 m: the coarsest the loader allows for this pad (d >= 8 dp), chosen for CPU time;
# - bed 0.2 x 0.2 x 0.2 m: chosen; 2.4 pad diameters wide (the paper: 7.2) and deep enough that
#   the pad stays 2h clear of the floor (measured: 49 mm at 6.5 ms); a confined
#   stability test, not a physical result;
# - end_time_s 0.015: chosen, past the maximum depth (measured: 49 mm at 6.5 ms);
# - TJ-1 material (paper Table 2) and SPEC.md section 1 numerics by default.
name: impact-v16-m1.5
numerics:
  particle_spacing_m: 0.01
domain:
  bed_size_m: [0.2, 0.2, 0.2]
bodies:
  - name: footpad
    shape: cylinder
    diameter_m: 0.083
    height_m: 0.2
    mass_kg: 1.5
    initial_gap_m: 0.002
    velocity_m_s: [0, 0, -16]
    motion: vertical
run:
  end_time_s: 0.015
  timeseries_every_steps: 5
  snapshot_every_steps: 0
