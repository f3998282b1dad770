# tiltops::control — the ground loop: reference, EKF, controllers, the command queue, the session.
file(GLOB TILTOPS_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_control STATIC ${TILTOPS_CONTROL_SOURCES})
add_library(tiltops::control ALIAS tiltops_control)
target_link_libraries(tiltops_control PUBLIC tiltops::sim SQLite::SQLite3 Threads::Threads PRIVATE tiltops_warnings)
