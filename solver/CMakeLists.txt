# sph_solver: the CUDA engine. Without a CUDA compiler a stub is built so that the program
# links and `--engine gpu` explains why it cannot run.
if(SPH_CUDA_AVAILABLE)
  add_library(sph_solver STATIC src/gpu_engine.cu src/gpu_engine_state.cu src/gpu_engine_domain.cu
    src/gpu_engine_mirror.cu)
  set_target_properties(sph_solver PROPERTIES CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON
    CUDA_SEPARABLE_COMPILATION OFF POSITION_INDEPENDENT_CODE ON)
  target_compile_options(sph_solver PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr --extended-lambda -lineinfo>)
  if(SPH_PTXAS_VERBOSE)  # the diagnostics preset; scripts/gpu-build.sh (its ptxas.txt)
    target_compile_options(sph_solver PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-Xptxas=-v>)
  endif()
  target_link_libraries(sph_solver PUBLIC sph_core PRIVATE CUDA::cudart_static)
  target_compile_definitions(sph_solver PUBLIC SPH_WITH_CUDA=1)
else()
  add_library(sph_solver STATIC src/gpu_stub.cpp)
  target_link_libraries(sph_solver PUBLIC sph_core)
endif()
target_include_directories(sph_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
