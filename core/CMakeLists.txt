# sph_core: scenes (parse, validate, resolve), particle generation, output writers.
# Shared by both engines and the app; contains no time loop.
file(GLOB SPH_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/particles/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/bodies/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/run/*.cpp)
add_library(sph_core STATIC ${SPH_CORE_SOURCES})
target_include_directories(sph_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(sph_core SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(sph_core PUBLIC sph_physics PRIVATE yaml-cpp nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})
add_dependencies(sph_core sph_build_commit)
target_include_directories(sph_core PRIVATE ${SPH_GENERATED_DIR})
target_compile_definitions(sph_core PRIVATE SPH_VERSION="${PROJECT_VERSION}"
  SPH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
sph_warnings(sph_core)
