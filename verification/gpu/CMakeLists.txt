sph_add_test(test_gpu_vs_cpu LABEL gpu SOURCES test_gpu_vs_cpu.cpp LIBS sph_solver sph_reference)
sph_add_test(test_gpu_symmetry LABEL gpu SOURCES test_gpu_symmetry.cpp LIBS sph_solver sph_reference)
