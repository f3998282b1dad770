# tiltops::station — stations attached to one session over a Unix-domain socket (issue 29):
# the host (one ConsoleController per station over one ConsoleSession, roles from the peer's
# credentials), the thread that draws their screens, and the thin client that shows what the
# host draws for it.
file(GLOB TILTOPS_STATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_station STATIC ${TILTOPS_STATION_SOURCES})
add_library(tiltops::station ALIAS tiltops_station)
target_link_libraries(tiltops_station PUBLIC tiltops::console nlohmann_json::nlohmann_json Threads::Threads PRIVATE tiltops_warnings)
