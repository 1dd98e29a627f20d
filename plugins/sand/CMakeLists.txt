find_package(Eigen3 3.3 REQUIRED NO_MODULE)
usph_add_behavior(sand SOURCES sand.cpp drucker_prager.cpp INSTALL_DESTINATION ${USPH_PLUGIN_SUBDIR})
target_link_libraries(sand PRIVATE Eigen3::Eigen)
