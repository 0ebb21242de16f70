# sph_distributed: MPI domain decomposition of the CPU engine (see README.md). Built only with
# SPH_WITH_MPI; nothing outside this folder includes mpi.h.
file(GLOB SPH_DISTRIBUTED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sph_distributed STATIC ${SPH_DISTRIBUTED_SOURCES})
target_include_directories(sph_distributed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_distributed PUBLIC sph_reference sph_core MPI::MPI_CXX)
sph_warnings(sph_distributed)

if(SPH_BUILD_TESTS)
  add_subdirectory(tests)
endif()
