# A third-party usph behavior with pair passes and a channel of its own, built only against an installed SDK:
#   cmake -S . -B build -G Ninja -DCMAKE_PREFIX_PATH=<usph install prefix> && cmake --build build
cmake_minimum_required(VERSION 3.22)
project(usph_cohesion_example VERSION 1.0.0 LANGUAGES CXX)

find_package(usph REQUIRED)

# cohesion.so lands in the build folder: point USPH_PLUGIN_PATH there (or install it into ${usph_PLUGIN_DIR}).
usph_add_behavior(cohesion SOURCES cohesion.cpp)
