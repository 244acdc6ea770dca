# bench/: the yardsticks of `drumca bench`'s whole-run rows (two
# straightforward implementations of the rules, kept out of libdrumca and
# checked against the reference by tests/test_bench.c) and, with
# DRUMCA_BENCH (the default, so that every build and CI compile them), the
# benchmark programs the studies run (attempt-floor.sh, colour-order.sh,
# sector-sched.sh build and run them). None is installed.
add_library(drumca_yardsticks STATIC straightforward.c compact.c)
target_compile_options(drumca_yardsticks PRIVATE ${DRUMCA_WARNINGS})
target_include_directories(drumca_yardsticks PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(drumca_yardsticks PUBLIC drumca)

if(DRUMCA_BENCH)
  foreach(program attempt_floor colour_order sector_sched)
    add_executable(${program} ${program}.c)
    target_compile_options(${program} PRIVATE ${DRUMCA_WARNINGS})
    target_include_directories(${program} PRIVATE ${PROJECT_SOURCE_DIR}/src
                               ${PROJECT_SOURCE_DIR}/src/engine)
    target_link_libraries(${program} PRIVATE drumca)
  endforeach()
endif()
