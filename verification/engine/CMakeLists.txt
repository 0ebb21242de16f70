sph_add_test(test_engine_unit LABEL unit SOURCES test_neighbours.cpp test_generation.cpp LIBS sph_reference)
sph_add_test(test_engine_verification LABEL verification
  SOURCES test_conservation.cpp test_geostatic.cpp test_pwave.cpp LIBS sph_reference)
