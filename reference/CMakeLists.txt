# sph_reference: the double-precision CPU engine (OpenMP). Its neighbour search, loops,
# reductions and time loop are its own; it shares only sph_physics and sph_core.
file(GLOB SPH_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sph_reference STATIC ${SPH_REFERENCE_SOURCES})
target_include_directories(sph_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_reference PUBLIC sph_core OpenMP::OpenMP_CXX)
sph_warnings(sph_reference)
