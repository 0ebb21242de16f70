# Header-only pointwise physics shared by the CPU (reference/) and GPU (solver/) engines.
add_library(sph_physics INTERFACE)
target_include_directories(sph_physics INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(sph_physics INTERFACE cxx_std_17)
