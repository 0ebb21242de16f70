# Broken on purpose: numerics.gravity_m_s2 is a boolean; booleans are not numbers. Expected error:
# "numerics.gravity_m_s2: expected a number, got the boolean 'true' (booleans are not numbers)"
name: broken-boolean-as-number
numerics:
  particle_spacing_m: 0.005
  gravity_m_s2: true
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies: []
run:
  end_time_s: 0.05
