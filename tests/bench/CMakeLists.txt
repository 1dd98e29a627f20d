# Speed benchmarks (print figures; never assert a time). Each has a smoke run in the bench label that keeps it
# building and running in CI; the full tables run under bench_full.
function(usph_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE usph_host)
  target_compile_definitions(${name} PRIVATE USPH_PLUGIN_DIR="${USPH_PLUGIN_OUTPUT_DIR}" USPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} fluid gravity)
endfunction()

# The 3D dam break at several sizes and thread counts: the full table is build/bin/bench_dambreak3d.
usph_bench(bench_dambreak3d)
add_test(NAME bench_dambreak3d_smoke COMMAND bench_dambreak3d --sizes 8000 --steps 3 --threads 2)
set_tests_properties(bench_dambreak3d_smoke PROPERTIES LABELS bench TIMEOUT 300)
add_test(NAME bench_dambreak3d_full COMMAND bench_dambreak3d)
set_tests_properties(bench_dambreak3d_full PROPERTIES LABELS bench_full TIMEOUT 3600)

# Blending overhead: two instances of one plugin merged into one pass call against one instance.
usph_bench(bench_blending)
add_test(NAME bench_blending_smoke COMMAND bench_blending --steps 5 --repeats 1)
set_tests_properties(bench_blending_smoke PROPERTIES LABELS bench TIMEOUT 300)

# Wall time per simulated second with each pressure solver on dambreak3d_bench.yaml.
usph_bench(bench_solvers)
add_test(NAME bench_solvers_smoke COMMAND bench_solvers --simulate 0.02 --spacing 0.05)
set_tests_properties(bench_solvers_smoke PROPERTIES LABELS bench TIMEOUT 300)
add_test(NAME bench_solvers_full COMMAND bench_solvers)
set_tests_properties(bench_solvers_full PROPERTIES LABELS bench_full TIMEOUT 3600)

# Meshing cost per frame against the simulation of that frame.
if(USPH_MESH)
  usph_bench(bench_mesh)
  target_link_libraries(bench_mesh PRIVATE usph_mesh)
  add_test(NAME bench_mesh_smoke COMMAND bench_mesh --repeat 1)
  set_tests_properties(bench_mesh_smoke PROPERTIES LABELS bench TIMEOUT 600)
endif()
