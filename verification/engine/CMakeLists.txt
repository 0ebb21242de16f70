sph_add_test(test_engine_unit LABEL unit SOURCES test_neighbours.cpp test_generation.cpp test_pair_schedule.cpp LIBS sph_reference)
sph_add_test(test_engine_verification LABEL verification
  SOURCES test_conservation.cpp test_geostatic.cpp test_pwave.cpp test_lander.cpp test_sound_speed.cpp test_symmetry.cpp test_terms.cpp test_body_force_parts.cpp test_pair_loop.cpp LIBS sph_reference)
# Issue 5: bit-identical restarts, the run driver's checkpoints and the watchdog (CPU engine).
sph_add_test(test_restart LABEL verification SOURCES test_restart.cpp LIBS sph_reference)
target_link_libraries(test_restart PRIVATE nlohmann_json::nlohmann_json)
