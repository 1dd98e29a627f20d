# Speed benchmark (prints figures; never asserts a time). The smoke run keeps it building and running in CI;
# the full table: build/bin/bench_dambreak3d (label bench_full).
add_executable(bench_dambreak3d bench_dambreak3d.cpp)
target_link_libraries(bench_dambreak3d PRIVATE usph_host)
target_compile_definitions(bench_dambreak3d PRIVATE USPH_PLUGIN_DIR="${USPH_PLUGIN_OUTPUT_DIR}")
add_dependencies(bench_dambreak3d fluid gravity)
add_test(NAME bench_dambreak3d_smoke COMMAND bench_dambreak3d --sizes 8000 --steps 3 --threads 2)
set_tests_properties(bench_dambreak3d_smoke PROPERTIES LABELS bench TIMEOUT 300)
add_test(NAME bench_dambreak3d_full COMMAND bench_dambreak3d)
set_tests_properties(bench_dambreak3d_full PROPERTIES LABELS bench_full TIMEOUT 3600)

# Blending overhead: two instances of one plugin merged into one pass call against one instance (prints figures).
add_executable(bench_blending bench_blending.cpp)
target_link_libraries(bench_blending PRIVATE usph_host)
target_compile_definitions(bench_blending PRIVATE USPH_PLUGIN_DIR="${USPH_PLUGIN_OUTPUT_DIR}" USPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_blending fluid gravity)
add_test(NAME bench_blending_smoke COMMAND bench_blending --steps 5 --repeats 1)
set_tests_properties(bench_blending_smoke PROPERTIES LABELS bench TIMEOUT 300)

# Meshing cost per frame against the simulation of that frame (prints figures; asserts nothing about time).
if(USPH_MESH)
  add_executable(bench_mesh bench_mesh.cpp)
  target_link_libraries(bench_mesh PRIVATE usph_host)
  target_compile_definitions(bench_mesh PRIVATE USPH_PLUGIN_DIR="${USPH_PLUGIN_OUTPUT_DIR}" USPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(bench_mesh fluid gravity)
  add_test(NAME bench_mesh_smoke COMMAND bench_mesh --repeat 1)
  set_tests_properties(bench_mesh_smoke PROPERTIES LABELS bench TIMEOUT 600)
endif()

# Wall time per simulated second with each pressure solver on dambreak3d_bench.yaml (prints figures).
add_executable(bench_solvers bench_solvers.cpp)
target_link_libraries(bench_solvers PRIVATE usph_host)
target_compile_definitions(bench_solvers PRIVATE USPH_PLUGIN_DIR="${USPH_PLUGIN_OUTPUT_DIR}" USPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_solvers fluid gravity)
add_test(NAME bench_solvers_smoke COMMAND bench_solvers --simulate 0.02 --spacing 0.05)
set_tests_properties(bench_solvers_smoke PROPERTIES LABELS bench TIMEOUT 300)
add_test(NAME bench_solvers_full COMMAND bench_solvers)
set_tests_properties(bench_solvers_full PROPERTIES LABELS bench_full TIMEOUT 3600)
