sph_add_test(test_io LABEL unit SOURCES test_run_directory.cpp test_timeseries_writer.cpp test_snapshot_writer.cpp
  test_checkpoint.cpp LIBS sph_core)
# The tests read the HDF5 files back with the C API.
target_include_directories(test_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_io PRIVATE ${HDF5_C_LIBRARIES})
# The rules both engines share around their passes (sph/run/engine_core.hpp).
sph_add_test(test_engine_core LABEL unit SOURCES test_engine_core.cpp LIBS sph_core)
# The early stop of run.stop_when (sph/run/stop_criteria.hpp) on synthetic histories.
sph_add_test(test_stop_criteria LABEL unit SOURCES test_stop_criteria.cpp LIBS sph_core)
# The peak of the axial force's moving averages (sph/run/windowed_peak.hpp, issue 17 item 2).
sph_add_test(test_windowed_peak LABEL unit SOURCES test_windowed_peak.cpp LIBS sph_core)
