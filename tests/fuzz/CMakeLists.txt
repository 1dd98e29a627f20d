# Fuzzing (libFuzzer, clang from Debian): configure a separate build with
#   CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DUSPH_FUZZ=ON
#   cmake --build build-fuzz --target fuzz_scene_parser fuzz_plugin_screen fuzz_checkpoint_restore
# (the build's other targets are instrumented too: CI runs the unit and ABI tests from it under ASan + UBSan)
#   ctest --test-dir build-fuzz -L fuzz            (short: a fixed number of executions per harness)
#   ctest --test-dir build-fuzz -L fuzz_long       (long)
# Seeds: the shipped and test scenes, the malformed-scene tests and every regression input (tests/fuzz/regressions);
# for the plugin screen, a built plugin, the ABI fixtures' sources' plugin and a few non-ELF files; for the checkpoint
# restore, valid states the harness writes itself.
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(h fuzz_scene_parser fuzz_plugin_screen fuzz_checkpoint_restore)
  add_executable(${h} ${h}.cpp)
  target_link_libraries(${h} PRIVATE usph_host)
  target_compile_options(${h} PRIVATE ${fuzz_flags})
  target_link_options(${h} PRIVATE ${fuzz_flags})
endforeach()

# Seed corpora, assembled at build time into the build tree (libFuzzer adds what it finds to the first folder).
set(scene_corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus_scene")
set(plugin_corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus_plugin")
set(restore_corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus_restore")
file(GLOB scene_seeds "${PROJECT_SOURCE_DIR}/examples/scenes/*.yaml" "${PROJECT_SOURCE_DIR}/tests/scenes/*.yaml"
     "${PROJECT_SOURCE_DIR}/tests/scenes/errors/*.yaml" "${PROJECT_SOURCE_DIR}/tests/output/*.yaml"
     "${CMAKE_CURRENT_SOURCE_DIR}/regressions/scene_*")
file(MAKE_DIRECTORY "${scene_corpus}" "${plugin_corpus}" "${restore_corpus}")
file(COPY ${scene_seeds} DESTINATION "${scene_corpus}")
file(GLOB restore_seeds "${CMAKE_CURRENT_SOURCE_DIR}/regressions/restore_*")
file(COPY ${restore_seeds} DESTINATION "${restore_corpus}")
file(GLOB plugin_seeds "${CMAKE_CURRENT_SOURCE_DIR}/regressions/plugin_*")
if(plugin_seeds)
  file(COPY ${plugin_seeds} DESTINATION "${plugin_corpus}")
endif()
file(WRITE "${plugin_corpus}/text.so" "this is a text file, not a shared library\n")
# A real plugin as the ELF seed.
add_custom_command(TARGET fuzz_plugin_screen POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy "$<TARGET_FILE:gravity>" "${plugin_corpus}/gravity.so")
add_dependencies(fuzz_plugin_screen gravity)

# Every regression input must pass (run once each), then a fixed number of new executions from the corpus.
foreach(h fuzz_scene_parser:${scene_corpus} fuzz_plugin_screen:${plugin_corpus} fuzz_checkpoint_restore:${restore_corpus})
  string(REPLACE ":" ";" parts "${h}")
  list(GET parts 0 name)
  list(GET parts 1 corpus)
  add_test(NAME ${name}_short COMMAND ${name} -runs=10000 -max_len=8192 -timeout=10 -rss_limit_mb=2048
           -print_final_stats=1 ${corpus})
  set_tests_properties(${name}_short PROPERTIES LABELS fuzz TIMEOUT 600)
  add_test(NAME ${name}_long COMMAND ${name} -runs=2000000 -max_len=65536 -timeout=10 -rss_limit_mb=2048
           -print_final_stats=1 ${corpus})
  set_tests_properties(${name}_long PROPERTIES LABELS fuzz_long TIMEOUT 7200)
  # The restore harness writes its seeds (valid states of its own simulation) into the corpus at start.
  set_property(TEST ${name}_short ${name}_long PROPERTY ENVIRONMENT "USPH_FUZZ_CORPUS=${corpus}")
endforeach()
