# drumca_step.cpp built against an installed drumca found by find_package:
#   cmake -S examples/cpp -B build-cpp -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-cpp && build-cpp/drumca_step
cmake_minimum_required(VERSION 3.18)
# C as well as C++: drumca's package finds its dependencies as the C
# library's (OpenMP's C component among them).
project(drumca_cpp_example LANGUAGES C CXX)

find_package(drumca 0.1 REQUIRED)

add_executable(drumca_step drumca_step.cpp)
target_link_libraries(drumca_step PRIVATE drumca::drumca)
set_target_properties(drumca_step PROPERTIES
  CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
