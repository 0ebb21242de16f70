add_executable(sph main.cpp run_command.cpp restart_command.cpp validate_command.cpp engine_choice.cpp
  default_scene.cpp)
target_link_libraries(sph PRIVATE sph_reference sph_solver sph_core CLI11::CLI11)
sph_warnings(sph)
