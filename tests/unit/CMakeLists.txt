usph_add_gtest(test_kernels LABEL unit SOURCES test_kernels.cpp LIBS usph_core)
usph_add_gtest(test_particle_store LABEL unit SOURCES test_particle_store.cpp LIBS usph_core)
usph_add_gtest(test_neighbor_grid LABEL unit SOURCES test_neighbor_grid.cpp LIBS usph_core)
# The list build's narrower vector forms, which a wider CPU never picks by itself.
foreach(cap avx2 sse2)
  add_test(NAME NeighborGrid.UnderSimdCap_${cap} COMMAND test_neighbor_grid --gtest_filter=NeighborGrid.*Brute*:NeighborGrid.ListForm*:NeighborGrid.ListsEqual*)
  set_tests_properties(NeighborGrid.UnderSimdCap_${cap} PROPERTIES ENVIRONMENT USPH_SIMD=${cap} LABELS unit)
endforeach()
usph_add_gtest(test_scheduler LABEL unit SOURCES test_scheduler.cpp LIBS usph_core)
usph_add_gtest(test_integrator LABEL unit SOURCES test_integrator.cpp LIBS usph_core)
usph_add_gtest(test_timeline LABEL unit SOURCES test_timeline.cpp LIBS usph_core)
usph_add_gtest(test_blending LABEL unit SOURCES test_blending.cpp LIBS usph_core)
usph_add_gtest(test_checkpoint_state LABEL unit SOURCES test_checkpoint_state.cpp LIBS usph_core)
usph_add_gtest(test_sdk_helpers LABEL unit SOURCES test_sdk_helpers.cpp LIBS usph_sdk)
usph_add_gtest(test_expression LABEL unit SOURCES test_expression.cpp LIBS usph_host)

# Typed handles: each mistake must stop compilation with the function name that says what is wrong.
foreach(case property_name_not_in_table:no_property_of_this_name_in_the_table
             vec3_property_as_scalar:this_property_is_a_vec3_use_vec3_handle
             channel_of_other_type:this_channel_has_another_element_type
             flat_channel_as_ragged:this_channel_is_flat_use_channel_handle)
  string(REPLACE ":" ";" parts "${case}")
  list(GET parts 0 file)
  list(GET parts 1 message)
  add_test(NAME sdk_handle_compile_error_${file}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -DBOOST_DLL_USE_STD_FS
            -I${PROJECT_SOURCE_DIR}/sdk/include -I${Boost_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${file}.cpp)
  set_tests_properties(sdk_handle_compile_error_${file} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${message}")
endforeach()

if(USPH_MESH)
  usph_add_gtest(test_particle_surface LABEL mesh SOURCES test_particle_surface.cpp LIBS usph_mesh)
endif()

usph_add_gtest(test_gltf_animation LABEL unit SOURCES test_gltf_animation.cpp LIBS usph_host)
target_compile_definitions(test_gltf_animation PRIVATE USPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
