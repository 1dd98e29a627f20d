# usph_mesh: particle surfaces (OpenVDB level sets and triangle meshes). Its own target so OpenVDB's heavy headers
# compile in one translation unit (particle_surface.cpp, about a minute), once.
add_library(usph_mesh STATIC particle_surface.cpp triangle_mesh.cpp)
target_include_directories(usph_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(usph_mesh PRIVATE ${USPH_OPENVDB_INCLUDE_DIRS})
target_link_libraries(usph_mesh PRIVATE ${USPH_OPENVDB_LIBRARIES} TBB::tbb)
