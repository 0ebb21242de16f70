# MPI tests: each executable runs under mpirun with a given number of ranks (one ctest test per
# rank count). OpenMPI refuses to run as root (CI may) and more ranks than cores unless told:
# the environment below allows both (other MPIs ignore these variables).
set(SPH_MPI_TEST_ENV
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  OMP_NUM_THREADS=1)

# sph_add_mpi_test(NAME LABEL RANKS "1;2" SOURCES ... LIBS ...)
function(sph_add_mpi_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "RANKS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_gtest_main.cpp)
  target_link_libraries(${name} PRIVATE sph_distributed ${T_LIBS} GTest::gtest)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/verification/support)
  target_compile_definitions(${name} PRIVATE SPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  sph_warnings(${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  foreach(np ${T_RANKS})
    if(MPIEXEC_EXECUTABLE)
      add_test(NAME ${name}_np${np}
               COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                       $<TARGET_FILE:${name}> ${MPIEXEC_POSTFLAGS})
    else()
      add_test(NAME ${name}_np${np} COMMAND sh -c "echo 'skipped: no mpiexec found when configuring'; exit 77")
    endif()
    set_tests_properties(${name}_np${np} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
                         ENVIRONMENT "${SPH_MPI_TEST_ENV}" SKIP_RETURN_CODE 77 PROCESSORS ${np})
  endforeach()
endfunction()

sph_add_mpi_test(test_distributed_unit LABEL unit RANKS "1;2;3" SOURCES test_collectives.cpp)
sph_add_mpi_test(test_decomposition LABEL unit RANKS "1;2;3" SOURCES test_decomposition.cpp test_gpu_rank_memory.cpp)
# GPU ranks sharing the host's GPU (label gpu: skipped without one, scripts/gpu-check.sh runs them).
sph_add_mpi_test(test_gpu_ranks LABEL gpu RANKS "1;2;3" SOURCES test_gpu_ranks.cpp LIBS sph_solver TIMEOUT 900)
foreach(np 1 2 3)
  # Reported as skipped, not passed, where the tests skip for want of a GPU (the skip message
  # of verification/support/require_gpu.hpp; with SPH_REQUIRE_GPU=1 they fail instead).
  set_tests_properties(test_gpu_ranks_np${np} PROPERTIES SKIP_REGULAR_EXPRESSION "no usable GPU: ")
endforeach()

# sph-mpi end to end against sph (python3 with h5py and numpy: Debian's /usr/bin/python3 first,
# as validation/analysis does, since the first python3 on PATH may be a pyenv one without them).
if(EXISTS /usr/bin/python3)
  set(SPH_MPI_TEST_PYTHON /usr/bin/python3)
else()
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(SPH_MPI_TEST_PYTHON ${Python3_EXECUTABLE})
endif()
# sph_add_sph_mpi_test(NAME SCRIPT LABEL): SCRIPT MPIEXEC SPH SPH_MPI SOURCE_DIR under that
# python, 2 ranks' worth of processors; exit 77 is a skip (no mpiexec, no h5py, no GPU).
function(sph_add_sph_mpi_test name script label)
  if(MPIEXEC_EXECUTABLE)
    add_test(NAME ${name}
             COMMAND ${SPH_MPI_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${MPIEXEC_EXECUTABLE}
                     $<TARGET_FILE:sph> $<TARGET_FILE:sph-mpi> ${CMAKE_SOURCE_DIR})
  else()
    add_test(NAME ${name} COMMAND sh -c "echo 'skipped: no mpiexec found when configuring'; exit 77")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT 900 SKIP_RETURN_CODE 77
                       ENVIRONMENT "${SPH_MPI_TEST_ENV}" PROCESSORS 2)
endfunction()
sph_add_sph_mpi_test(sph_mpi_end_to_end test_sph_mpi.py verification)
# sph-mpi --engine gpu on 2 ranks sharing the GPU, float32 and --precision float64, against
# sph run --engine gpu (label gpu: exit 77, skipped, without a GPU; a failure with SPH_REQUIRE_GPU=1).
sph_add_sph_mpi_test(sph_mpi_gpu_end_to_end test_sph_mpi_gpu.py gpu)
