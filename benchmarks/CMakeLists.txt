# Google Benchmark suites. Results with machine, commit and precision go to benchmarks/results/.
add_executable(bench_cpu_engine bench_cpu_engine.cpp)
target_link_libraries(bench_cpu_engine PRIVATE sph_reference sph_core benchmark::benchmark)
sph_warnings(bench_cpu_engine)

add_executable(bench_gpu_engine bench_gpu_engine.cpp)
target_link_libraries(bench_gpu_engine PRIVATE sph_solver sph_core benchmark::benchmark)
sph_warnings(bench_gpu_engine)
