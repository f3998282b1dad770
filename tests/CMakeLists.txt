find_package(GTest REQUIRED)
include(GoogleTest)

# Test files to leave out of this build (a regex on the file name): the sanitized pass of
# `scripts/bootstrap.sh test` leaves out the multi-day physics replays it does not run.
set(TILTOPS_TEST_EXCLUDE "" CACHE STRING "Regex of test files not to build")

# One test executable per module; tests/<module>/ mirrors <module>/.
foreach(module util sim service control persistence scripting campaign plot console cli)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(TILTOPS_TEST_EXCLUDE)
    list(FILTER sources EXCLUDE REGEX "${TILTOPS_TEST_EXCLUDE}")
  endif()
  if(sources)
    add_executable(tiltops_${module}_tests ${sources})
    target_include_directories(tiltops_${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(tiltops_${module}_tests PRIVATE tiltops::${module} GTest::gmock GTest::gtest_main tiltops_warnings)
    target_compile_definitions(tiltops_${module}_tests PRIVATE
      TILTOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TILTOPS_BINARY="$<TARGET_FILE:tiltops>")
    set(eigen <Eigen/Dense>)
    if(module MATCHES "^(util|plot)$")
      set(eigen "")  # below sim/: no Eigen on their include path
    endif()
    tiltops_precompile(tiltops_${module}_tests ${eigen} <nlohmann/json.hpp> <gtest/gtest.h>
                       <gmock/gmock.h>)
    gtest_discover_tests(tiltops_${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
  endif()
endforeach()

# Benchmarks (not tests): what a simulated day costs. Run build/tests/tiltops_benchmarks.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(tiltops_benchmarks benchmarks/run_benchmark.cpp)
  target_link_libraries(tiltops_benchmarks PRIVATE tiltops::scripting benchmark::benchmark tiltops_warnings)
  # The console's frame and pacing (issue 10): build/tests/tiltops_console_benchmarks.
  add_executable(tiltops_console_benchmarks benchmarks/console_benchmark.cpp)
  target_link_libraries(tiltops_console_benchmarks PRIVATE tiltops::console benchmark::benchmark tiltops_warnings)
  target_compile_definitions(tiltops_console_benchmarks PRIVATE TILTOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# End-to-end tests of the executable (CLI, procedures, the console in tmux).
include(${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/procedure_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/console_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/campaign_tests.cmake OPTIONAL)
# Issue 27: the Earth-orientation tests check sim/earth_orientation against ERFA called directly.
if(TARGET tiltops_sim_tests)
  target_link_libraries(tiltops_sim_tests PRIVATE PkgConfig::ERFA)
endif()
