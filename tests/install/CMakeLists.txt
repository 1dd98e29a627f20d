# Install test: `cmake --install`, then build the example plugins (examples/third_party_plugin: wind;
# examples/cohesion_plugin: surface tension) against the installed SDK alone and check their scenes.
set(_usph_make_program "")
if(CMAKE_GENERATOR MATCHES "Ninja")
  set(_usph_make_program "${CMAKE_MAKE_PROGRAM}")
endif()
add_test(NAME install_sdk_builds_third_party_plugins
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/install_and_run_examples.sh" "${PROJECT_BINARY_DIR}"
          "${PROJECT_SOURCE_DIR}/examples" "${CMAKE_COMMAND}" "${CMAKE_INSTALL_LIBDIR}"
          "${CMAKE_CXX_COMPILER}"
          "${_usph_make_program}")
# Compiling the plugin dominates (a few seconds); the timeout only catches a hang.
set_tests_properties(install_sdk_builds_third_party_plugins PROPERTIES LABELS install TIMEOUT 180)
