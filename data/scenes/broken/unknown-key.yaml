# Broken on purpose: material.poison_ratio is a misspelt key (poisson_ratio). Expected error:
# "material.poison_ratio: unknown key 'poison_ratio'; allowed keys here: ...; did you mean 'poisson_ratio'?"
name: broken-unknown-key
material:
  poison_ratio: 0.3
numerics:
  particle_spacing_m: 0.005
domain:
  bed_size_m: [0.25, 0.25, 0.12]
bodies:
  - name: footpad
    mass_kg: 1.5
run:
  end_time_s: 0.05
