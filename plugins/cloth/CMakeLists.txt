find_package(Eigen3 3.3 REQUIRED NO_MODULE)
usph_add_behavior(cloth SOURCES cloth.cpp rest_shape.cpp springs.cpp INSTALL_DESTINATION ${USPH_PLUGIN_SUBDIR})
target_link_libraries(cloth PRIVATE Eigen3::Eigen)
