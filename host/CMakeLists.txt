add_library(usph_host STATIC src/plugin_loader.cpp src/scene.cpp src/output.cpp src/study.cpp src/release_delay.cpp src/particle_budget.cpp src/set_motion.cpp src/sheet_shape.cpp src/emitter_spec.cpp src/plate_period.cpp src/granular_runout.cpp src/set_overlap.cpp src/expression.cpp
  src/output_spec.cpp src/mesh_output.cpp src/run_info.cpp src/elf_check.cpp src/checkpoint.cpp src/interrupt.cpp
  src/gltf_animation.cpp src/mesh_queries.cpp src/skin_shape.cpp src/skin_follow.cpp src/allocator_policy.cpp src/mesh_library.cpp)
target_include_directories(usph_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Compiled in batches of eight sources (a unity build): each source's own code is small beside the headers it parses
# (yaml-cpp, Boost, the standard library), and CI builds this library three times.
set_target_properties(usph_host PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# These two have members of types from their anonymous namespace, which gcc warns about outside the main file.
set_source_files_properties(src/expression.cpp src/gltf_animation.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
target_link_libraries(usph_host PUBLIC usph_core yaml-cpp Boost::headers ${CMAKE_DL_LIBS})
# Only gltf_animation.cpp includes assimp; Eigen for its transforms.
target_link_libraries(usph_host PRIVATE assimp::assimp Eigen3::Eigen)
target_compile_definitions(usph_host PUBLIC BOOST_DLL_USE_STD_FS USPH_PLUGIN_SUBDIR="${USPH_PLUGIN_SUBDIR}"
  USPH_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")

if(USPH_MESH)
  # Only the module (and its triangle mesh type): OpenVDB is mapped when a run writes its first mesh.
  target_link_libraries(usph_host PUBLIC usph_triangle_mesh)
  target_include_directories(usph_host PRIVATE ${PROJECT_SOURCE_DIR}/host/mesh)
  target_compile_definitions(usph_host PUBLIC USPH_HAVE_MESH
    PRIVATE USPH_MESH_MODULE_SUBDIR="${USPH_MESH_MODULE_SUBDIR}")
  add_dependencies(usph_host usph_mesh_module)
endif()

add_subdirectory(render)

add_executable(usph src/main.cpp)
target_link_libraries(usph PRIVATE usph_host usph_render)
install(TARGETS usph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/study_charts.py DESTINATION ${CMAKE_INSTALL_DATADIR}/usph/tools COMPONENT runtime)
