find_package(Eigen3 3.3 REQUIRED NO_MODULE)
usph_add_behavior(elastic SOURCES elastic.cpp rest_shape.cpp corotated.cpp plasticity.cpp damping.cpp
  INSTALL_DESTINATION ${USPH_PLUGIN_SUBDIR})
target_link_libraries(elastic PRIVATE Eigen3::Eigen)
