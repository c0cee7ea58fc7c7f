find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and behaviour tests of the core and the JSON I/O, through their public headers.
file(GLOB MAGCONE_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(magcone-tests ${MAGCONE_UNIT_TESTS})
target_link_libraries(magcone-tests PRIVATE magcone_io GTest::gtest GTest::gtest_main)
target_compile_definitions(magcone-tests PRIVATE
  MAGCONE_ASSETS_DIR="${MAGCONE_ASSETS_DIR}"
  MAGCONE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  MAGCONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(magcone-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_subdirectory(wmm)

# The method on the shared real recordings (skipped, with a message, when they are absent).
set(MAGCONE_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real recordings (../shared/data)")
add_executable(magcone-data-tests data/test_real_data.cpp)
target_link_libraries(magcone-data-tests PRIVATE magcone_io GTest::gtest GTest::gtest_main)
target_compile_definitions(magcone-data-tests PRIVATE MAGCONE_DEFAULT_DATA_DIR="${MAGCONE_DATA_DIR}")
gtest_discover_tests(magcone-data-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS data)

# End-to-end tests of magcone-cli: the real binary, its exit codes and outputs.
file(GLOB MAGCONE_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(MAGCONE_BUILD_CLI AND MAGCONE_CLI_TESTS)
  add_executable(magcone-cli-tests ${MAGCONE_CLI_TESTS})
  target_link_libraries(magcone-cli-tests PRIVATE magcone_io GTest::gtest GTest::gtest_main)
  target_compile_definitions(magcone-cli-tests PRIVATE
    MAGCONE_CLI_PATH="$<TARGET_FILE:magcone-cli>"
    MAGCONE_ASSETS_DIR="${MAGCONE_ASSETS_DIR}")
  add_dependencies(magcone-cli-tests magcone-cli)
  gtest_discover_tests(magcone-cli-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endif()

if(MAGCONE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(magcone-bench bench/bench_main.cpp)
  target_link_libraries(magcone-bench PRIVATE magcone_core benchmark::benchmark)
  # The speed target is checked here, in the benchmark target, not in timed unit tests.
  # Only meaningful for optimised builds.
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    add_test(NAME bench.pipeline_target
             COMMAND magcone-bench --check --benchmark_filter=BM_Pipeline --benchmark_min_time=0.5)
    add_test(NAME bench.replay_target
             COMMAND magcone-bench --check --benchmark_filter=BM_Replay --benchmark_min_time=0.5)
    set_tests_properties(bench.pipeline_target bench.replay_target PROPERTIES LABELS bench RUN_SERIAL TRUE)
  endif()
endif()
