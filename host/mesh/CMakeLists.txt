# usph_mesh: particle surfaces (OpenVDB level sets and triangle meshes). Its own target so OpenVDB's heavy headers
# compile in one translation unit (particle_surface.cpp, about a minute), once. The host reaches it only through the
# module libusph_mesh.so (mesh_module.hpp), loaded on the first mesh; the mesh tests and bench link it directly.
add_library(usph_triangle_mesh STATIC triangle_mesh.cpp)
target_include_directories(usph_triangle_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(usph_triangle_mesh PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(usph_mesh STATIC particle_surface.cpp)
target_include_directories(usph_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(usph_mesh PRIVATE ${USPH_OPENVDB_INCLUDE_DIRS})
target_link_libraries(usph_mesh PUBLIC usph_triangle_mesh PRIVATE ${USPH_OPENVDB_LIBRARIES} TBB::tbb)
set_target_properties(usph_mesh PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(usph_mesh_module MODULE mesh_module.cpp)
target_link_libraries(usph_mesh_module PRIVATE usph_mesh)
set_target_properties(usph_mesh_module PROPERTIES OUTPUT_NAME usph_mesh
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${USPH_MESH_MODULE_SUBDIR}")
install(TARGETS usph_mesh_module LIBRARY DESTINATION ${USPH_MESH_MODULE_SUBDIR} COMPONENT runtime)
