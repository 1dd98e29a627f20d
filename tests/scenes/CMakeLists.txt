# Scene validation: `usph check` on malformed scenes must give exit 2 and the exact file:line:column error.
usph_add_gtest(test_scene_errors LABEL scenes SOURCES test_scene_errors.cpp)
if(USPH_MESH)
  target_compile_definitions(test_scene_errors PRIVATE USPH_HAVE_MESH)
endif()
# The test runs the usph binary and loads the gravity plugin: build them first.
add_dependencies(test_scene_errors usph gravity heat elastic fluid)
usph_add_gtest(test_set_motion LABEL scenes SOURCES test_set_motion.cpp LIBS usph_host)
add_dependencies(test_set_motion heat)
