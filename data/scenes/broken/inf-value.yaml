# Broken on purpose: run.end_time_s is infinite. Expected error:
# "run.end_time_s: must be a finite number; got .inf"
name: broken-inf-value
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies:
  - name: footpad
run:
  end_time_s: .inf
