cmake_minimum_required(VERSION 3.22)
project(usph VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(USPH_BUILD_TESTS "Build the test suite" ON)
option(USPH_BUILD_EXAMPLES "Build the example scenes' plugins" ON)
option(USPH_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)
set(USPH_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
option(USPH_FUZZ "Instrument every target for libFuzzer, ASan and UBSan and add the harnesses (tests/fuzz); needs clang" OFF)

include(GNUInstallDirs)
set(USPH_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/usph/plugins")
# The surface-mesh module (host/mesh), loaded by the host on its first mesh.
set(USPH_MESH_MODULE_SUBDIR "${CMAKE_INSTALL_LIBDIR}/usph")
# Build-tree layout mirrors the install so the host finds plugins at ../<libdir>/usph/plugins from its binary.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(USPH_PLUGIN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/${USPH_PLUGIN_SUBDIR}")

add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
# GCC 12 reports a false -Wrestrict inside libstdc++'s std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(USPH_NATIVE)
  add_compile_options(-march=native)
endif()
if(USPH_SANITIZE)
  add_compile_options(-fsanitize=${USPH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${USPH_SANITIZE})
endif()

if(USPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "USPH_FUZZ needs clang (libFuzzer): CXX=clang++ cmake -S . -B build-fuzz -DUSPH_FUZZ=ON")
  endif()
  # Coverage for libFuzzer and the sanitizers in everything the harnesses call.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # At -O0 or -O1 (CI builds these at -O0) clang does not vectorize, and each `omp simd` pair loop would warn so.
  add_compile_options(-Wno-pass-failed)
endif()

find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)

# Surface meshes need OpenVDB (Debian libopenvdb-dev); without it the build has no `output: {mesh: ...}`.
find_path(USPH_OPENVDB_INCLUDE openvdb/openvdb.h)
find_path(USPH_IMATH_INCLUDE ImathConfig.h PATH_SUFFIXES Imath)
find_library(USPH_OPENVDB_LIBRARY openvdb)
find_library(USPH_IMATH_LIBRARY NAMES Imath Imath-3_1)
set(USPH_OPENVDB_FOUND OFF)
if(USPH_OPENVDB_INCLUDE AND USPH_IMATH_INCLUDE AND USPH_OPENVDB_LIBRARY AND USPH_IMATH_LIBRARY)
  set(USPH_OPENVDB_FOUND ON)
endif()
option(USPH_MESH "Surface mesh output (OpenVDB)" ${USPH_OPENVDB_FOUND})
if(USPH_MESH AND NOT USPH_OPENVDB_FOUND)
  message(FATAL_ERROR "USPH_MESH needs OpenVDB: apt-get install libopenvdb-dev (or configure with -DUSPH_MESH=OFF)")
endif()
set(USPH_OPENVDB_INCLUDE_DIRS ${USPH_OPENVDB_INCLUDE} ${USPH_IMATH_INCLUDE})
set(USPH_OPENVDB_LIBRARIES ${USPH_OPENVDB_LIBRARY} ${USPH_IMATH_LIBRARY})
message(STATUS "usph: surface meshes (OpenVDB): ${USPH_MESH}")

# ---- SDK (header-only interface target; installed for third-party plugin authors) ----
add_library(usph_sdk INTERFACE)
add_library(usph::sdk ALIAS usph_sdk)
# Exported as usph::sdk, the name usph_add_behavior() and plugin authors link.
set_target_properties(usph_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(usph_sdk INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(usph_sdk INTERFACE Boost::headers)
target_compile_definitions(usph_sdk INTERFACE BOOST_DLL_USE_STD_FS)
target_compile_features(usph_sdk INTERFACE cxx_std_20)
set(USPH_ADD_BEHAVIOR_OUTPUT_DIR "${USPH_PLUGIN_OUTPUT_DIR}")
include(sdk/cmake/usph_add_behavior.cmake)

add_subdirectory(core)
if(USPH_MESH)
  add_subdirectory(host/mesh)
endif()
add_subdirectory(host)
add_subdirectory(plugins)

if(USPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(USPH_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# ---- install: the usph command, plugins, SDK headers and the CMake package ----
install(DIRECTORY sdk/include/usph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT sdk)
install(FILES sdk/cmake/usph_add_behavior.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/usph COMPONENT sdk)
install(TARGETS usph_sdk EXPORT usphTargets COMPONENT sdk)
install(EXPORT usphTargets NAMESPACE usph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/usph COMPONENT sdk)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/usphConfig.cmake.in "${PROJECT_BINARY_DIR}/usphConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/usph)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/usphConfigVersion.cmake" COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/usphConfig.cmake" "${PROJECT_BINARY_DIR}/usphConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/usph COMPONENT sdk)
install(DIRECTORY examples/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/usph COMPONENT runtime)
