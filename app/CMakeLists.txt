add_executable(sph main.cpp default_scene.cpp)
target_link_libraries(sph PRIVATE sph_reference sph_solver sph_core CLI11::CLI11)
sph_warnings(sph)
