add_library(usph_core STATIC
  src/particle_store.cpp
  src/timeline.cpp
  src/cell_keys.cpp
  src/neighbor_grid.cpp
  src/neighbor_list_regions.cpp
  src/neighbor_list_row.cpp
  src/host_api.cpp
  src/simulation_build.cpp
  src/simulation_blend.cpp
  src/simulation_step.cpp
  src/simulation_views.cpp
  src/simulation_checkpoint.cpp
  src/simulation_pass_checks.cpp
  src/simulation_emit.cpp
  src/simulation_kinematic.cpp)
add_library(usph::core ALIAS usph_core)
target_include_directories(usph_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(usph_core PUBLIC usph_sdk TBB::tbb PRIVATE Eigen3::Eigen)
