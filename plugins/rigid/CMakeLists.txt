find_package(Eigen3 3.3 REQUIRED NO_MODULE)
usph_add_behavior(rigid SOURCES rigid.cpp body.cpp contact.cpp INSTALL_DESTINATION ${USPH_PLUGIN_SUBDIR})
target_link_libraries(rigid PRIVATE Eigen3::Eigen)
