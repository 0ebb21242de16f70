sph_add_test(test_scene_input LABEL unit SOURCES test_scene_loader.cpp test_scene_text.cpp test_scene_writer.cpp LIBS sph_core)
