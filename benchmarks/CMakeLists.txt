# Google Benchmark suites. Results with machine, commit and precision go to benchmarks/results/.
add_executable(bench_cpu_engine bench_cpu_engine.cpp)
target_link_libraries(bench_cpu_engine PRIVATE sph_reference sph_core benchmark::benchmark)
sph_warnings(bench_cpu_engine)

add_executable(bench_gpu_engine bench_gpu_engine.cpp)
target_link_libraries(bench_gpu_engine PRIVATE sph_solver sph_core benchmark::benchmark)
sph_warnings(bench_gpu_engine)

# Micro-benchmarks of the fused pieces (stress update, body reduction): CUDA only.
if(SPH_CUDA_AVAILABLE)
  add_executable(bench_gpu_kernels bench_gpu_kernels.cu)
  set_target_properties(bench_gpu_kernels PROPERTIES CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON)
  target_compile_options(bench_gpu_kernels PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr --extended-lambda>)
  target_link_libraries(bench_gpu_kernels PRIVATE sph_solver sph_core benchmark::benchmark CUDA::cudart_static)
endif()

# The results tracker (tools/track_results.py; Python with matplotlib, no build step): its
# tests on synthetic Google Benchmark JSON of each shape, the 5 % flag rule, and a run on the
# committed results/ (the known paper-size numbers, tracking/tracking.md current). A few
# seconds: label unit.
if(SPH_BUILD_TESTS)
  set(SPH_BENCHMARK_TOOLS_PYTHON "/usr/bin/python3" CACHE FILEPATH
      "Python 3 with matplotlib for benchmarks/tools")
  include(${PROJECT_SOURCE_DIR}/cmake/SphPythonChecks.cmake)
  sph_python_has_modules(_sph_benchmark_tools_python_ok WHO benchmarks/tools
                         PYTHON_VARIABLE SPH_BENCHMARK_TOOLS_PYTHON MODULES matplotlib)
  if(_sph_benchmark_tools_python_ok)
    add_test(NAME benchmarks_track_results
             COMMAND "${SPH_BENCHMARK_TOOLS_PYTHON}" -B -m unittest -v
                     benchmarks.tools.tests.test_track_results
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(benchmarks_track_results PROPERTIES LABELS unit TIMEOUT 300
                         ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_SOURCE_DIR}")
  endif()
endif()
