# The console's end-to-end test: the real tiltops in tmux at a fixed size (overrides on
# the : line, a bad command, resizes, quit and Ctrl-C, headless replay of operator.txt).
# Included from tests/CMakeLists.txt; needs tmux (skipped with a notice without it).
find_program(TILTOPS_TMUX tmux)
if(TILTOPS_TMUX)
  add_test(NAME console_e2e
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/console/e2e_console.sh $<TARGET_FILE:tiltops>
                   ${CMAKE_CURRENT_BINARY_DIR}/console_e2e ${PROJECT_SOURCE_DIR}/procedures)
  set_tests_properties(console_e2e PROPERTIES LABELS "console;e2e" TIMEOUT 120 RESOURCE_LOCK tmux
                       ENVIRONMENT "TILTOPS_PROCEDURES=${PROJECT_SOURCE_DIR}/procedures")
else()
  message(STATUS "tmux not found: the console end-to-end test (console_e2e) is not registered")
endif()

# Issue 28: the verdict line and summary.json carry the operational record; --fail-on.
add_test(NAME console_verdict COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/console/verdict_e2e.sh $<TARGET_FILE:tiltops>
                                      ${PROJECT_SOURCE_DIR})
set_tests_properties(console_verdict PROPERTIES LABELS "console;e2e" TIMEOUT 180)
