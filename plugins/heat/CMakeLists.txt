usph_add_behavior(heat SOURCES heat.cpp conduction.cpp INSTALL_DESTINATION ${USPH_PLUGIN_SUBDIR})
