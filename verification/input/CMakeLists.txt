sph_add_test(test_scene_input LABEL unit SOURCES test_scene_loader.cpp test_scene_text.cpp test_scene_writer.cpp LIBS sph_core)
# run.stop_when (the early stop): defaults, keys, types, ranges, the resolved scene.
sph_add_test(test_scene_stop_when LABEL unit SOURCES test_scene_stop_when.cpp LIBS sph_core)
