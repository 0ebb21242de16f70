# Broken on purpose: the flow list of bed_size_m is not closed (YAML syntax error). Expected
# error (no key): "YAML syntax error at line ..., column ...: ..."
name: broken-yaml-syntax
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12
bodies: []
run:
  end_time_s: 0.05
