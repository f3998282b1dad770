# tiltops::cli — the command line: the one executable's sub-commands (run, check, test,
# campaign, reference, plot, ephemeris, forecast, journal, help, ...), each a thin front end
# to the room that does the work, and main(). The top floor: nothing includes it.
file(GLOB TILTOPS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM TILTOPS_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(tiltops_cli STATIC ${TILTOPS_CLI_SOURCES})
add_library(tiltops::cli ALIAS tiltops_cli)
target_link_libraries(tiltops_cli PUBLIC tiltops::console tiltops::campaign tiltops::plot PRIVATE tiltops_warnings)

add_executable(tiltops main.cpp)
target_link_libraries(tiltops PRIVATE tiltops::cli tiltops_warnings)
set_target_properties(tiltops PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
