# Validation against experiment and analytic solutions. The coarse cases run in the default suite (label
# validation) with one worker thread each (thread_limit.cpp), as ctest runs them side by side; the fine ones run with
# `ctest -L validation_fine` (they set USPH_FINE) on every core.
foreach(t hydrostatic fluid_at_rest taylor_green dambreak timeline_scenes fluid_parameters dfsph heat elastic candle rigid sand ducky cloth emitter control)
  add_executable(test_${t} test_${t}.cpp thread_limit.cpp)
  target_link_libraries(test_${t} PRIVATE GTest::gtest_main usph_host TBB::tbb)
  target_compile_definitions(test_${t} PRIVATE USPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    USPH_REFDATA_DIR="${USPH_REFDATA_DIR}" USPH_PLUGIN_DIR="${USPH_PLUGIN_OUTPUT_DIR}")
  add_dependencies(test_${t} fluid gravity heat elastic rigid sand cloth control)
endforeach()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(test_elastic PRIVATE Eigen3::Eigen)
target_link_libraries(test_candle PRIVATE Eigen3::Eigen)
target_link_libraries(test_rigid PRIVATE Eigen3::Eigen)
target_link_libraries(test_ducky PRIVATE Eigen3::Eigen)
target_link_libraries(test_cloth PRIVATE Eigen3::Eigen)
target_link_libraries(test_emitter PRIVATE Eigen3::Eigen)
target_link_libraries(test_control PRIVATE Eigen3::Eigen)
add_test(NAME validation_hydrostatic_coarse COMMAND test_hydrostatic --gtest_filter=Hydrostatic.*)
add_test(NAME validation_fluid_at_rest COMMAND test_fluid_at_rest --gtest_filter=-*Fine.*)
add_test(NAME validation_taylor_green COMMAND test_taylor_green --gtest_filter=TaylorGreen.*)
add_test(NAME validation_dambreak_coarse COMMAND test_dambreak --gtest_filter=DamBreak.*)
add_test(NAME validation_timeline_coarse COMMAND test_timeline_scenes --gtest_filter=LayeredFluids.*:WaterToHoney.*)
add_test(NAME validation_fluid_parameters COMMAND test_fluid_parameters)
add_test(NAME validation_dfsph_coarse COMMAND test_dfsph)
add_test(NAME validation_heat COMMAND test_heat)
add_test(NAME validation_elastic_coarse COMMAND test_elastic --gtest_filter=-*Fine.*)
add_test(NAME validation_candle_coarse COMMAND test_candle --gtest_filter=Candle.*)
add_test(NAME validation_rigid_coarse COMMAND test_rigid --gtest_filter=-*Fine.*)
add_test(NAME validation_sand_coarse COMMAND test_sand --gtest_filter=-*Fine.*)
add_test(NAME validation_cloth COMMAND test_cloth --gtest_filter=-*Fine.*)
add_test(NAME validation_emitter COMMAND test_emitter)
add_test(NAME validation_control COMMAND test_control)
set_tests_properties(validation_hydrostatic_coarse validation_fluid_at_rest validation_taylor_green validation_dambreak_coarse validation_timeline_coarse
  validation_fluid_parameters validation_dfsph_coarse validation_heat validation_elastic_coarse validation_candle_coarse
  validation_rigid_coarse validation_sand_coarse validation_cloth validation_emitter validation_control PROPERTIES
  LABELS validation TIMEOUT 600 ENVIRONMENT USPH_TEST_THREADS=1)
# Seconds each took on one thread (2026-12-21), so that a fresh build's first ctest starts the longest first (later
# runs order by their own measured times): in order of the file, the last of them left a core idle for minutes.
foreach(cost rigid_coarse:130 control:90 cloth:70 elastic_coarse:55 timeline_coarse:50 candle_coarse:35
        fluid_at_rest:33 sand_coarse:21 dfsph_coarse:17 emitter:12 dambreak_coarse:7 hydrostatic_coarse:6)
  string(REPLACE ":" ";" pair ${cost})
  list(GET pair 0 name)
  list(GET pair 1 seconds)
  set_tests_properties(validation_${name} PROPERTIES COST ${seconds})
endforeach()
add_test(NAME validation_hydrostatic_fine COMMAND test_hydrostatic --gtest_filter=HydrostaticFine.*)
add_test(NAME validation_fluid_at_rest_fine COMMAND test_fluid_at_rest --gtest_filter=*Fine.*)
add_test(NAME validation_taylor_green_fine COMMAND test_taylor_green --gtest_filter=TaylorGreenFine.*)
add_test(NAME validation_dambreak_fine COMMAND test_dambreak --gtest_filter=DamBreakFine.*)
add_test(NAME validation_timeline_fine COMMAND test_timeline_scenes --gtest_filter=LayeredFluidsFine.*)
add_test(NAME validation_elastic_fine COMMAND test_elastic --gtest_filter=*Fine.*)
add_test(NAME validation_candle_fine COMMAND test_candle)
add_test(NAME validation_rigid_fine COMMAND test_rigid --gtest_filter=*Fine.*)
add_test(NAME validation_sand_fine COMMAND test_sand --gtest_filter=*Fine.*)
add_test(NAME validation_ducky_fine COMMAND test_ducky)
add_test(NAME validation_cloth_fine COMMAND test_cloth --gtest_filter=*Fine.*)
add_test(NAME validation_dambreak_sensitivity COMMAND test_dambreak --gtest_filter=DamBreakFineSensitivity.*)
set_tests_properties(validation_hydrostatic_fine validation_fluid_at_rest_fine validation_taylor_green_fine validation_dambreak_fine validation_timeline_fine
  validation_dambreak_sensitivity validation_elastic_fine validation_candle_fine validation_rigid_fine
  validation_sand_fine validation_ducky_fine validation_cloth_fine PROPERTIES
  LABELS validation_fine
  ENVIRONMENT USPH_FINE=1 TIMEOUT 3600)
add_test(NAME validation_dambreak_front_chart COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_dambreak_front_chart.py)
set_tests_properties(validation_dambreak_front_chart PROPERTIES LABELS validation TIMEOUT 120)
