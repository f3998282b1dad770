# tiltops::service — what the customer on the ground sees of the attitude: the beam on the
# Earth, EIRP, polarization, the earth stations' pointing, and the IESS-412 ephemeris the
# stations track with (docs/design.md, "Floor plan"). Below the ground loop, which watches it.
file(GLOB TILTOPS_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tiltops_service STATIC ${TILTOPS_SERVICE_SOURCES})
add_library(tiltops::service ALIAS tiltops_service)
target_link_libraries(tiltops_service PUBLIC tiltops::sim PRIVATE tiltops_warnings)
# Twice a frame in the session's service monitor (TILTOPS_HOT_PATH_OPTIONS, top level).
set_source_files_properties(service.cpp PROPERTIES COMPILE_OPTIONS "${TILTOPS_HOT_PATH_OPTIONS}")
