# Analytic verification of the header-only physics (SPEC.md §4 items that need no SPH engine).
sph_add_test(test_physics_unit LABEL unit SOURCES test_compare.cpp test_kernels.cpp test_eigen_artificial.cpp
  test_compensated_sum.cpp test_boundary_treatments.cpp LIBS sph_physics)
# The hand-written 3x3 algebra and eigen-decomposition against Eigen (issue 15, item 9).
sph_add_test(test_against_eigen LABEL unit SOURCES test_against_eigen.cpp LIBS sph_physics Eigen3::Eigen)
sph_add_test(test_constitutive LABEL verification SOURCES test_drucker_prager.cpp test_rigid_body.cpp
  test_oedometer_cycle.cpp LIBS sph_physics)

