# sph_distributed: MPI domain decomposition of the CPU and GPU engines (see README.md). Built only with
# SPH_WITH_MPI; nothing outside this folder includes mpi.h.
file(GLOB SPH_DISTRIBUTED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sph_distributed STATIC ${SPH_DISTRIBUTED_SOURCES})
target_include_directories(sph_distributed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_distributed PUBLIC sph_reference sph_solver sph_core MPI::MPI_CXX)
target_link_libraries(sph_distributed PRIVATE nlohmann_json::nlohmann_json)
sph_warnings(sph_distributed)

# sph-mpi sits next to sph (build/app/): mpirun -np N build/app/sph-mpi run SCENE -o DIR
add_executable(sph-mpi app/sph_mpi_main.cpp)
target_link_libraries(sph-mpi PRIVATE sph_distributed CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(sph-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/app)
sph_warnings(sph-mpi)

if(SPH_BUILD_TESTS)
  add_subdirectory(tests)
endif()
