# tiltops::console — the ncurses operator console: the views (drawn into a Canvas), the
# terminal, the operator's and instructor's input, rewind. The command line starts it (cli/).
file(GLOB TILTOPS_CONSOLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_console STATIC ${TILTOPS_CONSOLE_SOURCES})
add_library(tiltops::console ALIAS tiltops_console)
target_link_libraries(tiltops_console PUBLIC tiltops::scripting tiltops::plot PkgConfig::NCURSESW PRIVATE tiltops_warnings)
