# Broken on purpose: bodies[0].mass_kg is a string, not a number. Expected error:
# "bodies[0].mass_kg: expected a number, got the string 'heavy'"
name: broken-wrong-type
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies:
  - name: footpad
    mass_kg: heavy
run:
  end_time_s: 0.05
