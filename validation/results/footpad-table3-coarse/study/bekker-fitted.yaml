# Bekker set fitted to an SPH plate-sinkage run by validation/study (run_study.py).
# Law: p = (k_c/b + k_phi) z^n; SI units, k_c in N/m^(n+1), k_phi in N/m^(n+2).
name: tj1-sph-plate-sinkage-fit
source: "Fit of p = k_eq z^n (sph-theory fit) to the SPH plate-sinkage run runs/footpad-table3-coarse/plate-sinkage (scene data/scenes/validation/plate-sinkage-coarse.yaml; footpad radius b = 0.0415 m; sinkage window 10.000-100.005 mm; 400 samples): k_eq = 2.13694e+07 +- 4.71e+06 N/m^(n+2), n = 1.9191 +- 0.0879, R^2 = 0.614384."
notes: "One plate size gives only k_eq = k_c/b + k_phi at its b; written as k_c = 0, k_phi = k_eq (exact for b = the footpad radius; for other radii it assumes no size effect). Not measured data: the SPH model's own pressure-sinkage law."
exponent_n: 1.9190955727
k_c_n_per_m_pow_n_plus_1: 0.0
k_phi_n_per_m_pow_n_plus_2: 21369369.0883
