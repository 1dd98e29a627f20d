# Run output: VTK frames read back by VTK (Debian's /usr/bin/python3 with python3-vtk9), the .pvd, stats.csv.
usph_add_gtest(test_output LABEL output SOURCES test_output.cpp)
# The test runs the usph binary on gravity scenes: build both first.
add_dependencies(test_output usph gravity)
if(USPH_MESH)
  usph_add_gtest(test_mesh_output LABEL mesh SOURCES test_mesh_output.cpp)
  add_dependencies(test_mesh_output usph gravity)
  target_compile_definitions(test_mesh_output PRIVATE USPH_MESH_MODULE_SUBDIR="${USPH_MESH_MODULE_SUBDIR}")
endif()
usph_add_gtest(test_render LABEL output SOURCES test_render.cpp LIBS usph_render)
add_dependencies(test_render usph gravity fluid)
# The ParaView script, headless through pvpython (skipped when ParaView is not installed).
add_test(NAME ParaviewOpenRun.HidesTheBoundaryAndSavesAScreenshot
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview_open_run.sh $<TARGET_FILE:usph>)
set_tests_properties(ParaviewOpenRun.HidesTheBoundaryAndSavesAScreenshot PROPERTIES LABELS output SKIP_RETURN_CODE 77 TIMEOUT 300)
# Checkpoints: kill -9 and Ctrl-C mid-run, resume, byte-equal output; refusal of another scene's or build's.
usph_add_gtest(test_checkpoint LABEL output SOURCES test_checkpoint.cpp)
add_dependencies(test_checkpoint usph gravity fluid rigid)
