usph_add_behavior(control SOURCES control.cpp coverage.cpp steering.cpp INSTALL_DESTINATION ${USPH_PLUGIN_SUBDIR})
