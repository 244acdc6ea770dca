# drumca_step built against an installed drumca found by find_package:
#   cmake -S examples/cmake -B build-example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-example && build-example/drumca_step
cmake_minimum_required(VERSION 3.18)
project(drumca_example LANGUAGES C)

find_package(drumca 0.1 REQUIRED)

# The shared library (drumca::drumca) and the static one
# (drumca::drumca_static), from the same source as the pkg-config example.
add_executable(drumca_step ../c-pkgconfig/drumca_step.c)
target_link_libraries(drumca_step PRIVATE drumca::drumca)

add_executable(drumca_step_static ../c-pkgconfig/drumca_step.c)
target_link_libraries(drumca_step_static PRIVATE drumca::drumca_static)

set_target_properties(drumca_step drumca_step_static PROPERTIES
  C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
