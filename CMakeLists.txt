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
option(SPH_BUILD_TESTS "Build the tests" ON)
option(SPH_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)

include(cmake/warnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(GSL)   # optional: used only by analytic verification tools

set(SPH_CUDA_AVAILABLE OFF)
if(SPH_ENABLE_CUDA)
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(SPH_CUDA_AVAILABLE ON)
  endif()
endif()

# Git commit, recorded in every summary.json and benchmark result.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE SPH_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SPH_GIT_COMMIT)
  set(SPH_GIT_COMMIT "unknown")
endif()

add_subdirectory(physics)
add_subdirectory(core)
add_subdirectory(reference)
add_subdirectory(app)

if(SPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(verification)
endif()
if(SPH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
