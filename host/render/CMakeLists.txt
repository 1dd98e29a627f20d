# usph_render: headless preview pictures of run folders (`usph render`): frames read back, particles splatted
# in software, PNG through libpng.
find_package(PNG REQUIRED)
add_library(usph_render STATIC frame_reader.cpp image.cpp bitmap_font.cpp splat_renderer.cpp render_command.cpp)
target_include_directories(usph_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usph_render PUBLIC usph_host PRIVATE PNG::PNG)
