# ABI tests: one fixture plugin per loader failure mode plus good, throwing and NaN behaviors. Fixtures go to
# their own folder (never the plugin folder), so `usph plugins` and normal runs never see them.
set(USPH_ABI_FIXTURE_DIR "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
file(MAKE_DIRECTORY "${USPH_ABI_FIXTURE_DIR}")
# Non-plugins that are not built: a text file and an empty file, both named like shared libraries.
file(WRITE "${USPH_ABI_FIXTURE_DIR}/garbage.so" "this is a text file, not a shared library\n")
file(WRITE "${USPH_ABI_FIXTURE_DIR}/empty.so" "")

# A plain shared library without the usph_v1 section.
add_library(abi_fx_plain MODULE fixtures/plain.cpp)
set_target_properties(abi_fx_plain PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${USPH_ABI_FIXTURE_DIR}")

set(usph_abi_fixtures abi_fx_plain)
foreach(f good screen throws nan missing_entry abi_major2 real_size4 newer_minor oversized_behavior
          oversized_library null_kernel unadvertised dup_a dup_b init_failed builtin_channel shape_a shape_b
          bad_default create_fails abi_1_0 scatter on_request on_request_unasked channel_flag_unknown)
  usph_add_behavior(abi_fx_${f} SOURCES fixtures/${f}.cpp OUTPUT_DIRECTORY "${USPH_ABI_FIXTURE_DIR}")
  list(APPEND usph_abi_fixtures abi_fx_${f})
endforeach()

foreach(t test_plugin_loader test_good_fixture_runs test_plugin_failures test_plugin_cli)
  usph_add_gtest(abi_${t} LABEL abi SOURCES ${t}.cpp LIBS usph_host)
  target_compile_definitions(abi_${t} PRIVATE USPH_FIXTURE_DIR="${USPH_ABI_FIXTURE_DIR}")
  add_dependencies(abi_${t} ${usph_abi_fixtures})
endforeach()
# The command-line tests run the usph binary with the shipped plugins.
add_dependencies(abi_test_plugin_cli usph fluid gravity)
