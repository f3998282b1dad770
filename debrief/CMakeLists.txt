# tiltops::debrief — `tiltops debrief RUN_DIR`: a rehearsal's report (issue 29) from the run's
# session journal alone (read-only, persistence/journal_reader.hpp): every fault with its
# injection, detection, the operator's response, the recovery and the impact, and figures
# through gnuplot. Reads files only (no session, no curses).
file(GLOB TILTOPS_DEBRIEF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_debrief STATIC ${TILTOPS_DEBRIEF_SOURCES})
add_library(tiltops::debrief ALIAS tiltops_debrief)
target_include_directories(tiltops_debrief PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tiltops_debrief PUBLIC tiltops::persistence tiltops::util PRIVATE tiltops_warnings)
