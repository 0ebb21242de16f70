cmake_minimum_required(VERSION 3.25)
project(footpad_sph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPH_ENABLE_CUDA "Build the CUDA engine when a CUDA compiler is found" ON)
option(SPH_REQUIRE_CUDA "Fail the configure when no CUDA compiler is found (instead of building the stub)" OFF)
option(SPH_PTXAS_VERBOSE "Print ptxas's register and spill counts of every kernel (diagnostics)" OFF)
# The GPU architecture, named here only: Hopper (H100, H200), the machines the device tool lends.
set(SPH_CUDA_ARCHITECTURES 90 CACHE STRING "CUDA architectures of the GPU engine (CMAKE_CUDA_ARCHITECTURES)")
option(SPH_BUILD_TESTS "Build the tests" ON)
option(SPH_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)
option(SPH_BUILD_VALIDATION "Build the validation layer (theory models, run analysis)" ON)
# Host code for this machine's instruction set (-march=native): about 10 % faster CPU engine on
# the 2-core build machine, from fused multiply-adds (benchmarks/results/README.md, 2026-12-18),
# but the binary then runs only on such processors and its float64 results differ in the last
# bits from a portable build's. Off: the portable x86-64 baseline, the same bits everywhere.
option(SPH_NATIVE_ARCH "Compile host C++ for the building machine's processor (-march=native)" OFF)
if(SPH_NATIVE_ARCH)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()

include(cmake/warnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(GSL)   # optional: used only by analytic verification tools

# MPI domain decomposition (distributed/): on by default where MPI's C++ bindings are found, so
# that a machine without MPI still builds everything else.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  set(SPH_MPI_DEFAULT ON)
else()
  set(SPH_MPI_DEFAULT OFF)
endif()
option(SPH_WITH_MPI "Build the MPI domain decomposition (distributed/, sph-mpi)" ${SPH_MPI_DEFAULT})
if(SPH_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "SPH_WITH_MPI=ON but MPI (C++) was not found: install libopenmpi-dev openmpi-bin "
                      "(scripts/install-deps.sh) or configure with -DSPH_WITH_MPI=OFF")
endif()
message(STATUS "footpad-sph: MPI domain decomposition (SPH_WITH_MPI): ${SPH_WITH_MPI}")

set(SPH_CUDA_AVAILABLE OFF)
message(STATUS "footpad-sph: checking for CUDA (SPH_ENABLE_CUDA=${SPH_ENABLE_CUDA})")
if(SPH_ENABLE_CUDA)
  include(CheckLanguage)
  if(NOT CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX} AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES ${SPH_CUDA_ARCHITECTURES})
    endif()
    enable_language(CUDA)
    find_package(CUDAToolkit REQUIRED)
    set(SPH_CUDA_AVAILABLE ON)
  endif()
endif()
if(SPH_REQUIRE_CUDA AND NOT SPH_CUDA_AVAILABLE)
  message(FATAL_ERROR "SPH_REQUIRE_CUDA=ON (the cuda presets) but no CUDA compiler was found: install the CUDA "
                      "toolkit (nvcc at /usr/local/cuda/bin) or use the cpu preset")
endif()

# Git commit, recorded in every summary.json and benchmark result: regenerated at every build
# (SPH_GIT_COMMIT_OVERRIDE for copies without .git, such as the GPU machine's).
set(SPH_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(sph_build_commit ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${SPH_GENERATED_DIR}/sph_build_commit.h
          -DOVERRIDE=${SPH_GIT_COMMIT_OVERRIDE} -P ${CMAKE_SOURCE_DIR}/cmake/write_commit.cmake
  BYPRODUCTS ${SPH_GENERATED_DIR}/sph_build_commit.h
  COMMENT "Recording the git commit")

add_subdirectory(physics)
add_subdirectory(core)
add_subdirectory(reference)
add_subdirectory(solver)
add_subdirectory(app)

if(SPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(verification)
endif()
# After the tests' set-up: distributed/ registers its own (mpirun) tests.
if(SPH_WITH_MPI)
  add_subdirectory(distributed)
elseif(SPH_BUILD_TESTS)
  # Shown as skipped, with the reason, where the decomposition is not built.
  add_test(NAME distributed_not_built COMMAND sh -c
           "echo 'skipped: the MPI domain decomposition is not built (SPH_WITH_MPI=OFF: MPI not found or turned off)'; exit 77")
  set_tests_properties(distributed_not_built PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
endif()
if(SPH_BUILD_VALIDATION)
  add_subdirectory(validation)
endif()
if(SPH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
