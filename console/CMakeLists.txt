# tiltops::console — the ncurses operator console and the command-line front end.
file(GLOB TILTOPS_CONSOLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM TILTOPS_CONSOLE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(tiltops_console STATIC ${TILTOPS_CONSOLE_SOURCES})
add_library(tiltops::console ALIAS tiltops_console)
target_link_libraries(tiltops_console PUBLIC tiltops::scripting tiltops::plot PkgConfig::NCURSESW PRIVATE tiltops_warnings)

add_executable(tiltops main.cpp)
# Until cli/ is its own room above station/ (issue 29), the dispatcher in console/ names
# station/'s commands: station follows console on the link line.
target_link_libraries(tiltops PRIVATE tiltops::console tiltops::station tiltops_warnings)
set_target_properties(tiltops PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
