usph_add_behavior(fluid SOURCES fluid.cpp wcsph.cpp dfsph.cpp boundary.cpp hydrostatic_start.cpp INSTALL_DESTINATION ${USPH_PLUGIN_SUBDIR})
# `#pragma omp simd` on the force loop (vectorized reductions, no OpenMP runtime); sqrt without errno, so it vectorizes.
target_compile_options(fluid PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd -fno-math-errno>)
